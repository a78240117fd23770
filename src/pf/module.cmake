# pf: the SE(2) particle filter (motion model, SAD and PRec observations, resampling, estimate).
# projectObb lives in sonar, regions in labels.
flsim_module(pf
  SOURCES src/pf/pf_params.cpp src/pf/pf_model.cpp src/pf/motion_model.cpp src/pf/observation.cpp
          src/pf/resampling.cpp src/pf/pose_estimate.cpp src/pf/particle_init.cpp src/pf/particle_filter.cpp
          src/pf/pf_benchmark.cpp src/pf/pf_params_yaml.cpp src/pf/detection_proposal.cpp
  DEPS flsim_labels)
list(APPEND FLSIM_CLI_LIBS flsim_pf)
flsim_test(pf_test
  SOURCES tests/pf/pf_math_test.cpp tests/pf/motion_model_test.cpp tests/pf/observation_test.cpp
          tests/pf/resampling_test.cpp tests/pf/pose_estimate_test.cpp tests/pf/particle_filter_test.cpp
          tests/pf/pf_params_yaml_test.cpp tests/pf/sensor_reset_test.cpp
  DEPS flsim_pf)
