# eval: the paper's experiments (Sec. IV) on flsim's plant: plan, parallel runs from one render
# per mission, shards and merge, scores, report, plots.
flsim_module(eval
  SOURCES src/eval/eval_config.cpp src/eval/run_scores.cpp src/eval/evaluation.cpp src/eval/eval_report.cpp
  DEPS flsim_mission flsim_dataset)
list(APPEND FLSIM_CLI_LIBS flsim_eval)
flsim_test(eval_test
  SOURCES tests/eval/mission_frames_test.cpp tests/eval/run_scores_test.cpp tests/eval/eval_config_test.cpp
          tests/eval/evaluation_test.cpp tests/eval/eval_cmd_test.cpp
  DEPS flsim_eval)
if(TARGET eval_test)
  add_dependencies(eval_test flsim)
endif()
