# mission: the closed loop (render -> perceive -> filter), its records, metrics, plots and
# benchmarks.
flsim_module(mission
  SOURCES src/mission/mission_setup.cpp src/mission/mission_options.cpp src/mission/mission_run.cpp
          src/mission/mission_report.cpp src/mission/mission_benchmark.cpp
          src/mission/mission_frames.cpp
  DEPS flsim_pf flsim_perception flsim_nav)
list(APPEND FLSIM_CLI_LIBS flsim_mission)
flsim_test(mission_test
  SOURCES tests/mission/mission_run_test.cpp tests/mission/mission_report_test.cpp
          tests/mission/mission_options_test.cpp tests/mission/mission_cmd_test.cpp
  DEPS flsim_mission)
if(TARGET mission_test)
  add_dependencies(mission_test flsim)
endif()
