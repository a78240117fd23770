#pragma once
// Subcommands of the flsim tool. Each registers its flags on the CLI11 app and runs by calling
// the library; errors surface as flsim::Error and main() prints them as one line.
#include <CLI/CLI.hpp>

#include <string>

#include "flsim/geometry/pose.h"

namespace flsim::cli {

void addRenderCommand(CLI::App& app);
void addValidateProjectionCommand(CLI::App& app);
void addBenchCommand(CLI::App& app);

/// Parses "x,y,z,yaw_deg" (or with ",roll_deg,pitch_deg") into a pose; throws Error naming
/// `flag` and the bad value.
Pose3 parsePoseFlag(const std::string& text, const std::string& flag);

}  // namespace flsim::cli
