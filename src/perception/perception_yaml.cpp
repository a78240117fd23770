#include "flsim/perception/perception_yaml.h"

#include "flsim/util/error.h"
#include "flsim/util/yaml_reader.h"

namespace flsim {

SimulatedDetectorParams parseSimulatedDetectorParams(const YAML::Node& node, const std::string& where) {
  SimulatedDetectorParams p;
  YamlMap m(node, where);
  p.min_pixels = m.integer("min_pixels", p.min_pixels);
  p.miss_probability = m.number("miss_probability", p.miss_probability);
  p.center_noise_px = m.number("center_noise_px", p.center_noise_px);
  p.angle_noise_rad = degToRad(m.number("angle_noise_deg", radToDeg(p.angle_noise_rad)));
  p.size_noise = m.number("size_noise", p.size_noise);
  p.class_confusion = m.number("class_confusion", p.class_confusion);
  p.false_positives_per_frame = m.number("false_positives_per_frame", p.false_positives_per_frame);
  p.false_positive_min_px = m.number("false_positive_min_px", p.false_positive_min_px);
  p.false_positive_max_px = m.number("false_positive_max_px", p.false_positive_max_px);
  m.finish();
  p.validate(where);
  return p;
}

SimulatedPlaceParams parseSimulatedPlaceParams(const YAML::Node& node, const std::string& where) {
  SimulatedPlaceParams p;
  YamlMap m(node, where);
  p.min_pixels = m.integer("min_pixels", p.min_pixels);
  p.wrong_region_probability = m.number("wrong_region_probability", p.wrong_region_probability);
  p.none_probability = m.number("none_probability", p.none_probability);
  p.false_region_probability = m.number("false_region_probability", p.false_region_probability);
  m.finish();
  p.validate(where);
  return p;
}

}  // namespace flsim
