// libFuzzer entry point; see harness.h.
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  flsim::fuzz::missionYaml(data, size);
  return 0;
}
