# labels: place regions, class ids, OBBs measured on frames (projectObb lives in sonar).
flsim_module(labels
  SOURCES src/labels/place_region.cpp src/labels/obb_from_pixels.cpp
  DEPS flsim_sonar)
list(APPEND FLSIM_CLI_LIBS flsim_labels)
flsim_test(labels_test SOURCES tests/labels/place_region_test.cpp tests/labels/obb_from_pixels_test.cpp
           DEPS flsim_labels)
