# dataset: pose grids, collision checks, labels, Ultralytics OBB / classify and DOTA writers,
# manifest, resume and shards (`flsim dataset`).
find_package(ZLIB REQUIRED)  # the dataset's PNG encoder (zlib also underlies libpng and OpenCV)
flsim_module(dataset
  SOURCES src/dataset/dataset_config.cpp src/dataset/pose_plan.cpp src/dataset/image_labels.cpp
          src/dataset/preview.cpp src/dataset/progress.cpp src/dataset/png_encoder.cpp
          src/dataset/dataset_generator.cpp
  DEPS flsim_labels ZLIB::ZLIB)
target_compile_definitions(flsim_dataset PRIVATE FLSIM_VERSION="${PROJECT_VERSION}")
list(APPEND FLSIM_CLI_LIBS flsim_dataset)
flsim_test(dataset_test
  SOURCES tests/dataset/dataset_config_test.cpp tests/dataset/pose_plan_test.cpp
          tests/dataset/image_labels_test.cpp tests/dataset/dataset_generator_test.cpp
          tests/dataset/progress_test.cpp
  DEPS flsim_dataset)
if(TARGET dataset_test)
  add_dependencies(dataset_test flsim)  # the resume-after-kill test runs the tool
endif()
