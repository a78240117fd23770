# libFuzzer targets (configure with clang and -DFLSIM_FUZZ=ON; see tools/fuzz.sh).
add_library(flsim_fuzz_harness STATIC harness.cpp)
target_link_libraries(flsim_fuzz_harness PUBLIC flsim_sonar flsim_nav)
foreach(target scene sonar mission mesh)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE flsim_fuzz_harness)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()
