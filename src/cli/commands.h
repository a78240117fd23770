#pragma once
// Subcommands of the flsim tool. Each registers its flags on the CLI11 app and runs by calling
// the library; errors surface as flsim::Error and main() prints them as one line.
#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include <limits>
#include <string>
#include <type_traits>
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
/// Makes an empty value of any flag or argument of `app` and its subcommands an error ("--mode ''"
/// is a mistake, not a request for the default).
void rejectEmptyValues(CLI::App& app);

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

/// The value of a whole-number flag that was not given (any value a user gives, negative ones
/// included, is then checked, not mistaken for "not given").
constexpr long kNotGiven = std::numeric_limits<long>::min();

/// A CLI11 check that a flag's value is a whole number in [0, max], in decimal digits.
CLI::Validator wholeNumber(unsigned long long max);
/// Adds the flag `--seed` to `cmd`: a whole number >= 0 (CLI11 alone would take "-1" into an
/// unsigned seed as 2^64 - 1, and into a signed one as "not given").
template <typename T>
CLI::Option* addSeedOption(CLI::App* cmd, T& seed, const std::string& description) {
  static_assert(std::is_integral_v<T>, "a seed is a whole number");
  return cmd->add_option("--seed", seed, description)->check(wholeNumber(std::numeric_limits<T>::max()));
}

/// Parses "x,y,z,yaw_deg" (or with ",roll_deg,pitch_deg") into a pose; throws Error naming
/// `flag` and the bad value.
Pose3 parsePoseFlag(const std::string& text, const std::string& flag);

}  // namespace flsim::cli
