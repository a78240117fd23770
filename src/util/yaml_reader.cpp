#include "flsim/util/yaml_reader.h"

#include <cmath>
#include <filesystem>
#include <set>

#include "flsim/util/error.h"

namespace flsim {

std::string yamlWhere(const std::string& context, const std::string& key) {
  const bool file_level = !context.empty() && context.back() == ':';
  return context + (file_level ? " " : ".") + key;
}

YAML::Node loadYamlFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path + ": is a folder, not a YAML file");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(path + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw Error(path + ": line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1) +
                ": " + e.msg);
  } catch (const std::exception& e) {  // an I/O error while reading
    throw Error(path + ": cannot read file: " + e.what());
  }
}

void requireUniqueKeys(const YAML::Node& map, const std::string& context) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) throw Error(yamlWhere(context, key) + ": key given twice");
  }
}

YamlMap::YamlMap(const YAML::Node& node, std::string context) : node_(node), context_(std::move(context)) {
  if (!node_.IsMap()) {
    const bool file_level = !context_.empty() && context_.back() == ':';
    throw Error(context_ + (file_level ? " " : ": ") + "expected a mapping of keys to values");
  }
  requireUniqueKeys(node_, context_);
}

bool YamlMap::has(const std::string& key) const {
  return static_cast<bool>(node_[key]);
}

std::string YamlMap::where(const std::string& key) const {
  return yamlWhere(context_, key);
}

double yamlNumber(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw Error(where + ": expected a number");
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    throw Error(where + ": expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v)) throw Error(where + ": must be finite, got " + node.Scalar());
  return v;
}

double YamlMap::number(const std::string& key) {
  if (!has(key)) throw Error(where(key) + ": required key is missing");
  used_.insert(key);
  return yamlNumber(node_[key], where(key));
}

double YamlMap::number(const std::string& key, double fallback) {
  return has(key) ? number(key) : fallback;
}

long YamlMap::integer(const std::string& key, long fallback) {
  if (!has(key)) return fallback;
  const double v = number(key);
  if (v < 0 || v != std::floor(v) || v > 1e12)
    throw Error(where(key) + ": expected a whole number >= 0, got " + formatNumber(v));
  return static_cast<long>(v);
}

std::string YamlMap::string(const std::string& key) {
  if (!has(key)) throw Error(where(key) + ": required key is missing");
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) throw Error(where(key) + ": expected a string");
  return n.Scalar();
}

std::string YamlMap::string(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : fallback;
}

bool YamlMap::boolean(const std::string& key, bool fallback) {
  if (!has(key)) return fallback;
  used_.insert(key);
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    throw Error(where(key) + ": expected true or false, got '" + node_[key].Scalar() + "'");
  }
}

size_t YamlMap::choice(const std::string& key, std::initializer_list<const char*> options) {
  if (!has(key)) return 0;
  const std::string value = string(key);
  size_t i = 0;
  std::string list;
  for (const char* o : options) {
    if (value == o) return i;
    list += (i++ ? (i == options.size() ? " or " : ", ") : "") + std::string(o);
  }
  throw Error(where(key) + ": must be " + list + ", got \"" + value + "\"");
}

std::vector<double> YamlMap::numbers(const std::string& key, size_t size) {
  if (!has(key)) throw Error(where(key) + ": required key is missing");
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) throw Error(where(key) + ": expected a list of numbers");
  if (size > 0 && n.size() != size)
    throw Error(where(key) + ": expected " + std::to_string(size) + " numbers, got " + std::to_string(n.size()));
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) out.push_back(yamlNumber(n[i], where(key) + "[" + std::to_string(i) + "]"));
  return out;
}

YAML::Node YamlMap::child(const std::string& key) {
  used_.insert(key);
  return node_[key];
}

void YamlMap::finish() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (!used_.count(key)) throw Error(where(key) + ": unknown key");
  }
}

}  // namespace flsim
