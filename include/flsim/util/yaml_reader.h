#pragma once
// Strict YAML reading. Every struct is read from YAML in exactly one place, through YamlMap,
// which knows where it is ("plant.yaml: assets[1].pose") so errors name the file and key, and
// which rejects keys nobody asked for instead of silently ignoring a typo.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <set>
#include <string>
#include <vector>

namespace flsim {

/// Parses a YAML file; throws Error("<path>: line L, column C: <reason>") on failure, and
/// Error naming the path when it is a folder or cannot be read.
YAML::Node loadYamlFile(const std::string& path);

/// Where a key of the mapping `context` names is: "file.yaml: sonar" + "key" gives
/// "file.yaml: sonar.key", and "file.yaml:" + "key" gives "file.yaml: key".
std::string yamlWhere(const std::string& context, const std::string& key);

/// Throws Error naming the key ("<context>.<key>: key given twice") if the mapping `map` has a
/// key more than once (YAML forbids it; yaml-cpp keeps both, and a lookup finds the first).
/// YamlMap checks its mapping; call it for mappings read without one.
void requireUniqueKeys(const YAML::Node& map, const std::string& context);

/// A YAML mapping being read. Call finish() after reading to reject unknown keys.
class YamlMap {
 public:
  /// Throws unless `node` is a mapping with no key twice. `context` prefixes every error
  /// ("file.yaml: sonar").
  YamlMap(const YAML::Node& node, std::string context);

  bool has(const std::string& key) const;
  /// Context string for a child key, e.g. "plant.yaml: assets[0].mesh".
  std::string where(const std::string& key) const;
  const std::string& context() const { return context_; }

  /// A finite number; throws naming the key when it is missing, not a number, or NaN/inf.
  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  /// A whole number >= 0.
  long integer(const std::string& key, long fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  bool boolean(const std::string& key, bool fallback);
  /// One of `options`, returned as its index; the first option is the default when the key is
  /// missing. Anything else throws naming the key, the value and the options.
  size_t choice(const std::string& key, std::initializer_list<const char*> options);
  /// A sequence of finite numbers; `size` > 0 demands exactly that many.
  std::vector<double> numbers(const std::string& key, size_t size = 0);
  /// The raw child node (marks the key as used).
  YAML::Node child(const std::string& key);

  /// Throws naming the first key that was never read.
  void finish() const;

 private:
  YAML::Node node_;
  std::string context_;
  std::set<std::string> used_;
};

/// Reads a scalar node as a finite double; `where` names it in the error.
double yamlNumber(const YAML::Node& node, const std::string& where);

}  // namespace flsim
