# Tests of the core modules; later modules register theirs in src/<module>/module.cmake.
flsim_test(geometry_test SOURCES geometry/pose_test.cpp DEPS flsim_geometry)
# GCC 12 false positive inside Eigen's AVX-512 max reduction (_mm512_max_pd, GCC PR 105593).
target_compile_options(geometry_test PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)
flsim_test(util_test SOURCES util/yaml_reader_test.cpp util/staged_output_test.cpp util/npy_test.cpp
                           util/stage_pipeline_test.cpp util/aligned_vector_test.cpp
           DEPS flsim_util)
flsim_test(scene_test SOURCES scene/mesh_test.cpp scene/scene_loader_test.cpp scene/ray_scene_test.cpp
                             scene/seabed_texture_test.cpp
           DEPS flsim_scene)
flsim_test(sonar_test SOURCES sonar/projection_test.cpp sonar/sonar_config_test.cpp sonar/renderer_test.cpp
           sonar/fan_remap_test.cpp
           DEPS flsim_sonar)
flsim_test(cli_test SOURCES cli/cli_test.cpp DEPS flsim_util nlohmann_json::nlohmann_json)
add_dependencies(cli_test flsim)
flsim_test(fuzz_regression_test SOURCES fuzz/fuzz_regression_test.cpp fuzz/harness.cpp DEPS flsim_sonar flsim_nav)
