#pragma once
// Fuzz harnesses: each feeds bytes to one of flsim's input loaders the way a user's file would
// reach it. A clean rejection is a flsim::Error; any other exception, crash, hang or leak is a
// bug. The same functions run under libFuzzer (tests/fuzz/fuzz_*.cpp) and, over the corpus and
// the regression inputs, as an ordinary test (fuzz_regression_test.cpp).
#include <cstddef>
#include <cstdint>
#include <string>

namespace flsim::fuzz {

/// Scene YAML through loadScene (meshes it names are loaded too).
void sceneYaml(const uint8_t* data, size_t size);
/// Sonar YAML through loadSonarConfig.
void sonarYaml(const uint8_t* data, size_t size);
/// Mission YAML through loadMission (the scene it names is not loaded).
void missionYaml(const uint8_t* data, size_t size);
/// Mesh bytes through loadMesh; the first byte picks the format (obj, stl, ply, gltf, dae).
void mesh(const uint8_t* data, size_t size);

/// A per-process scratch file path with the given extension.
std::string scratchPath(const std::string& extension);

}  // namespace flsim::fuzz
