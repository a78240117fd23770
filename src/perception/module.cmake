# perception: detector and place-recogniser interfaces (one virtual call per frame) and their
# simulated implementations.
flsim_module(perception
  SOURCES src/perception/detection.cpp src/perception/detector_classes.cpp src/perception/simulated_perception.cpp
          src/perception/perception_yaml.cpp
  DEPS flsim_labels)
list(APPEND FLSIM_CLI_LIBS flsim_perception)
flsim_test(perception_test SOURCES tests/perception/simulated_perception_test.cpp DEPS flsim_perception)
