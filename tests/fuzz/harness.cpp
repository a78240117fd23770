#include "harness.h"

#include <unistd.h>

#include <fstream>

#include "flsim/nav/mission.h"
#include "flsim/scene/scene.h"
#include "flsim/sonar/sonar_config_yaml.h"
#include "flsim/util/error.h"

namespace flsim::fuzz {

std::string scratchPath(const std::string& extension) {
  return "/tmp/flsim-fuzz-" + std::to_string(::getpid()) + extension;
}

namespace {

std::string writeScratch(const uint8_t* data, size_t size, const std::string& extension) {
  const std::string path = scratchPath(extension);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

template <typename Fn>
void expectCleanError(Fn&& fn) {
  try {
    fn();
  } catch (const Error&) {
    // The clean outcome for malformed input. Anything else propagates and is reported.
  }
}

}  // namespace

void sceneYaml(const uint8_t* data, size_t size) {
  const std::string path = writeScratch(data, size, ".yaml");
  expectCleanError([&] { (void)loadScene(path); });
}

void sonarYaml(const uint8_t* data, size_t size) {
  const std::string path = writeScratch(data, size, ".yaml");
  expectCleanError([&] { (void)loadSonarConfig(path); });
}

void missionYaml(const uint8_t* data, size_t size) {
  const std::string path = writeScratch(data, size, ".yaml");
  expectCleanError([&] { (void)loadMission(path); });
}

void mesh(const uint8_t* data, size_t size) {
  static const char* kExt[] = {".obj", ".stl", ".ply", ".gltf", ".dae"};
  if (size == 0) return;
  const std::string path = writeScratch(data + 1, size - 1, kExt[data[0] % 5]);
  expectCleanError([&] { (void)loadMesh(path, "z", 1.0); });
}

}  // namespace flsim::fuzz
