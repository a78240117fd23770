#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <utility>
#include <vector>

#include "commands.h"
#include "flsim/util/error.h"

namespace flsim::cli {
namespace {

// Function-local statics: safe to use from other translation units' static initialisers.
std::vector<std::pair<int, AddCommandFn>>& commands() {
  static std::vector<std::pair<int, AddCommandFn>> list;
  return list;
}
std::vector<std::pair<int, BenchFn>>& benches() {
  static std::vector<std::pair<int, BenchFn>> list;
  return list;
}

}  // namespace

CommandRegistrar::CommandRegistrar(int order, AddCommandFn add) {
  commands().emplace_back(order, add);
}
BenchRegistrar::BenchRegistrar(int order, BenchFn fn) {
  benches().emplace_back(order, fn);
}

void addRegisteredCommands(CLI::App& app) {
  auto list = commands();
  std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [order, add] : list) add(app);
}

void runRegisteredBenches(const BenchContext& ctx, nlohmann::json& report) {
  auto list = benches();
  std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [order, fn] : list) fn(ctx, report);
}

void checkDestination(const std::string& path, const std::string& flag) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(path).parent_path();
  const fs::path folder = parent.empty() ? fs::path(".") : parent;
  std::error_code ec;
  require(fs::is_directory(folder, ec), flag + ": " + path + ": folder " + folder.string() + " does not exist");
  require(!fs::is_directory(path, ec), flag + ": " + path + ": is a directory");
  require(::access(folder.c_str(), W_OK) == 0, flag + ": " + path + ": folder " + folder.string() + " is not writable");
}

}  // namespace flsim::cli
