#pragma once
// Subcommands of the flsim tool. Each registers its flags on the CLI11 app and runs by calling
// the library; errors surface as flsim::Error and main() prints them as one line.
#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "flsim/geometry/pose.h"

namespace flsim::cli {

/// Each subcommand file defines one registrar at namespace scope:
///   static const CommandRegistrar kRegistrar{20, addRenderCommand};
/// `order` fixes the order in `flsim --help`. main() adds them all.
using AddCommandFn = void (*)(CLI::App&);
struct CommandRegistrar {
  CommandRegistrar(int order, AddCommandFn add);
};
/// The registered subcommands, sorted by order.
void addRegisteredCommands(CLI::App& app);

/// `flsim bench` sections: each adds its figures (JSON keys) to the one report. Registered like
/// commands; `frames_hint` scales the work (the --frames flag).
struct BenchContext {
  std::string scene_path;
  int frames{200};
  int rounds{5};
};
using BenchFn = void (*)(const BenchContext& ctx, nlohmann::json& report);
struct BenchRegistrar {
  /// `name` selects the section with `flsim bench --only`.
  BenchRegistrar(int order, const char* name, BenchFn fn);
};
/// The sections' names, in order.
std::vector<std::string> registeredBenchNames();
/// Runs the sections named in `only` (every section if it is empty), in order.
void runRegisteredBenches(const BenchContext& ctx, nlohmann::json& report, const std::vector<std::string>& only);

/// Throws Error naming `flag` and `path` unless the file `path` can be written: its folder
/// exists, is a folder and is writable, and `path` is not a folder. Commands call it before
/// any work, so a bad destination fails at once, not after minutes of computing.
void checkDestination(const std::string& path, const std::string& flag);

/// Parses "x,y,z,yaw_deg" (or with ",roll_deg,pitch_deg") into a pose; throws Error naming
/// `flag` and the bad value.
Pose3 parsePoseFlag(const std::string& text, const std::string& flag);

}  // namespace flsim::cli
