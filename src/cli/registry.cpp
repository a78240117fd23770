#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>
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
struct Bench {
  int order;
  std::string name;
  BenchFn fn;
};
std::vector<Bench>& benches() {
  static std::vector<Bench> list;
  return list;
}
std::vector<Bench> sortedBenches() {
  auto list = benches();
  std::stable_sort(list.begin(), list.end(), [](const Bench& a, const Bench& b) { return a.order < b.order; });
  return list;
}

}  // namespace

CommandRegistrar::CommandRegistrar(int order, AddCommandFn add) {
  commands().emplace_back(order, add);
}
BenchRegistrar::BenchRegistrar(int order, const char* name, BenchFn fn) {
  benches().push_back({order, name, fn});
}

void addRegisteredCommands(CLI::App& app) {
  auto list = commands();
  std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [order, add] : list) add(app);
}

std::vector<std::string> registeredBenchNames() {
  std::vector<std::string> names;
  for (const Bench& b : sortedBenches()) names.push_back(b.name);
  return names;
}

void runRegisteredBenches(const BenchContext& ctx, nlohmann::json& report, const std::vector<std::string>& only) {
  for (const Bench& b : sortedBenches())
    if (only.empty() || std::find(only.begin(), only.end(), b.name) != only.end()) b.fn(ctx, report);
}

CLI::Validator wholeNumber(unsigned long long max) {
  return CLI::Validator(
      [max](const std::string& value) {
        const std::string rule = "must be a whole number in [0, " + std::to_string(max) + "], got '" + value + "'";
        if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos) return rule;
        errno = 0;
        const unsigned long long v = std::strtoull(value.c_str(), nullptr, 10);
        return errno == ERANGE || v > max ? rule : std::string();
      },
      "", "whole number");
}

void rejectEmptyValues(CLI::App& app) {
  static const CLI::Validator non_empty(
      [](const std::string& value) { return value.empty() ? std::string("must not be empty") : std::string(); }, "",
      "non-empty");
  for (CLI::Option* opt : app.get_options())
    if (opt->get_items_expected_max() > 0) opt->check(non_empty);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) rejectEmptyValues(*sub);
}

void checkDestination(const std::string& path, const std::string& flag) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(path).parent_path();
  const fs::path folder = parent.empty() ? fs::path(".") : parent;
  std::error_code ec;
  require(fs::is_directory(folder, ec) || !fs::exists(folder, ec),
          flag + ": " + path + ": " + folder.string() + " is a file, not a folder");
  require(fs::is_directory(folder, ec), flag + ": " + path + ": folder " + folder.string() + " does not exist");
  require(!fs::is_directory(path, ec), flag + ": " + path + ": is a directory");
  require(::access(folder.c_str(), W_OK) == 0, flag + ": " + path + ": folder " + folder.string() + " is not writable");
}

}  // namespace flsim::cli
