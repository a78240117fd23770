#pragma once
// The one place the simulated perception parameters are read from YAML. Angles carry _deg here
// only. Seeds are not read: the mission derives them from its run seed.
#include <yaml-cpp/yaml.h>

#include <string>

#include "flsim/perception/simulated_perception.h"

namespace flsim {

/// Keys (all optional, over the defaults): min_pixels, miss_probability, center_noise_px,
/// angle_noise_deg, size_noise, class_confusion, false_positives_per_frame,
/// false_positive_min_px, false_positive_max_px. Validates; `where` prefixes errors.
SimulatedDetectorParams parseSimulatedDetectorParams(const YAML::Node& node, const std::string& where);

/// Keys: min_pixels, wrong_region_probability, none_probability, false_region_probability.
SimulatedPlaceParams parseSimulatedPlaceParams(const YAML::Node& node, const std::string& where);

}  // namespace flsim
