#pragma once
// The one place PfParams is read from YAML. Angles carry _deg here only.
#include <yaml-cpp/yaml.h>

#include <string>

#include "flsim/pf/pf_params.h"

namespace flsim {

/// Reads keys over the defaults and validates. Keys (all optional; unknown keys are errors):
///   motion: {alpha1, alpha2, alpha3, alpha4, min_translation_std_m, min_rotation_std_deg}
///   sad: {eta}
///   prec: {alpha}
///   resample: {ess_threshold, roughen_xy_m, roughen_yaw_deg}
///   recovery: {enabled, alpha_slow, alpha_fast, centre_m: [x, y], radius_m}
///   orbit: {fraction}
///   kld: {enabled, bin_xy_m, bin_yaw_deg, error, z, min_particles, max_particles}
///   estimate: {cell_xy_m, cell_yaw_deg, max_modes}
/// `where` prefixes errors ("run.yaml: pf"). `recovery_centre_given`, when non-null, tells
/// whether recovery.centre_m was in the file (callers may otherwise centre it themselves).
PfParams parsePfParams(const YAML::Node& node, const std::string& where, bool* recovery_centre_given = nullptr);

}  // namespace flsim
