#pragma once
// The whole content of a file as bytes ("" if it cannot be read), for tests comparing outputs.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace flsim::testing {

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace flsim::testing
