#include "flsim/scene/scene_description.h"

#include <cmath>

#include "flsim/util/error.h"

namespace flsim {

void Material::validate(const std::string& where) const {
  require(reflectivity > 0.0 && reflectivity <= 1.0,
          where + ".reflectivity: must be in (0, 1], got " + formatNumber(reflectivity));
  require(specular >= 0.0 && specular <= 1.0, where + ".specular: must be in [0, 1], got " + formatNumber(specular));
  require(roughness > 0.0 && roughness <= 10.0,
          where + ".roughness: must be in (0, 10], got " + formatNumber(roughness));
}

double WaterSpec::absorptionDbPerM(double frequency_hz, double depth_m) const {
  if (absorption_db_per_m) return *absorption_db_per_m;
  // Ainslie & McColm (1998), J. Acoust. Soc. Am. 103(3): boric acid, magnesium sulphate and
  // pure-water terms; f in kHz, depth in km, result in dB/km.
  const double f = frequency_hz * 1e-3;
  const double T = temperature_c, S = salinity_ppt, z = std::max(0.0, depth_m) * 1e-3;
  const double f1 = 0.78 * std::sqrt(S / 35.0) * std::exp(T / 26.0);
  const double f2 = 42.0 * std::exp(T / 17.0);
  const double boric = 0.106 * f1 * f * f / (f1 * f1 + f * f) * std::exp((ph - 8.0) / 0.56);
  const double mgso4 = 0.52 * (1.0 + T / 43.0) * (S / 35.0) * f2 * f * f / (f2 * f2 + f * f) * std::exp(-z / 6.0);
  const double water = 0.00049 * f * f * std::exp(-(T / 27.0 + z / 17.0));
  return (boric + mgso4 + water) * 1e-3;
}

}  // namespace flsim
