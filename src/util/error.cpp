#include "flsim/util/error.h"

#include <cmath>
#include <cstdio>

namespace flsim {

std::string formatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", value);
  return buf;
}

void requireInRange(double value, double lo, double hi, const std::string& where) {
  require(std::isfinite(value) && value >= lo && value <= hi,
          where + ": must be in [" + formatNumber(lo) + ", " + formatNumber(hi) + "], got " + formatNumber(value));
}

}  // namespace flsim
