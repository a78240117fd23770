// Every seed-corpus and regression input of the fuzzers, replayed through the same harnesses
// in the ordinary build: an input that once crashed a loader stays fixed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "harness.h"

namespace fs = std::filesystem;

namespace {

std::vector<uint8_t> readBytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

template <typename Harness>
int replay(const std::string& target, Harness&& harness) {
  int n = 0;
  for (const char* root : {"tests/fuzz/corpus/", "tests/fuzz/regressions/"}) {
    const fs::path dir = fs::path(FLSIM_SOURCE_DIR) / root / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      const auto bytes = readBytes(e.path());
      SCOPED_TRACE(e.path().string());
      EXPECT_NO_THROW(harness(bytes.data(), bytes.size()));
      ++n;
    }
  }
  return n;
}

TEST(FuzzRegression, SceneInputsFailCleanly) {
  EXPECT_GT(replay("scene", flsim::fuzz::sceneYaml), 3);
}
TEST(FuzzRegression, SonarInputsFailCleanly) {
  EXPECT_GT(replay("sonar", flsim::fuzz::sonarYaml), 3);
}
TEST(FuzzRegression, MissionInputsFailCleanly) {
  EXPECT_GT(replay("mission", flsim::fuzz::missionYaml), 3);
}
TEST(FuzzRegression, MeshInputsFailCleanly) {
  EXPECT_GT(replay("mesh", flsim::fuzz::mesh), 3);
}

}  // namespace
