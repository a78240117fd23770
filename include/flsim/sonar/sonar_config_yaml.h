#pragma once
// The one place SonarConfig is read from YAML. Angles carry _deg at this boundary only.
#include <yaml-cpp/yaml.h>

#include <string>

#include "flsim/sonar/sonar_config.h"

namespace flsim {

/// Reads keys over the Gemini 720i defaults and validates. `where` prefixes errors.
SonarConfig parseSonarConfig(const YAML::Node& node, const std::string& where);
/// Reads a sonar YAML file (the whole file is the sonar mapping).
SonarConfig loadSonarConfig(const std::string& path);

}  // namespace flsim
