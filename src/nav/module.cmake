# nav: missions, ground-truth trajectories, INS/DVL error model, dead reckoning, trajectory
# files and the plotting used by mission and eval reports. Reads the scene for asset poses.
flsim_module(nav
  SOURCES src/nav/mission.cpp src/nav/trajectory.cpp src/nav/ins_model.cpp src/nav/dead_reckoning.cpp
          src/nav/trajectory_io.cpp src/nav/plot.cpp
  DEPS flsim_geometry flsim_scene)
list(APPEND FLSIM_CLI_LIBS flsim_nav)
# The tests also use the sonar projection (the shipped missions must keep assets in the fan).
flsim_test(nav_test SOURCES tests/nav/mission_test.cpp tests/nav/trajectory_test.cpp tests/nav/ins_model_test.cpp
                            tests/nav/trajectory_io_test.cpp tests/nav/plot_test.cpp tests/nav/trajectory_cmd_test.cpp
           DEPS flsim_nav flsim_sonar)
if(TARGET nav_test)
  add_dependencies(nav_test flsim)
endif()
