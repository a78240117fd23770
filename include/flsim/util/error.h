#pragma once
// Errors raised by flsim. Every message names what is wrong (file, key, value) so the CLI can
// print it as one line and exit non-zero.
#include <stdexcept>
#include <string>

namespace flsim {

/// The one exception type the library throws for bad input or failed I/O. The message is a
/// complete sentence fragment such as "scene.yaml: assets[2].mesh: file not found: x.obj".
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// Throws Error(what) unless `condition` holds.
inline void require(bool condition, const std::string& what) {
  if (!condition) throw Error(what);
}

/// Formats a double for error messages without trailing noise ("0.5", "nan", "-inf").
std::string formatNumber(double value);

/// Throws Error("<where>: must be in [lo, hi], got <value>") unless `value` is finite and in
/// [lo, hi]; give `value` in the units the user wrote it in (degrees, not the radians kept).
void requireInRange(double value, double lo, double hi, const std::string& where);

}  // namespace flsim
