#include "flsim/dataset/dataset_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "flsim/util/error.h"
#include "flsim/util/yaml_reader.h"

namespace fs = std::filesystem;

namespace flsim {

const char* splitName(Split s) {
  switch (s) {
    case Split::kTrain:
      return "train";
    case Split::kVal:
      return "val";
    case Split::kTest:
      return "test";
  }
  return "?";
}

const char* obbSourceName(ObbSource s) {
  return s == ObbSource::kPose ? "pose" : "pixels";
}

ObbSource parseObbSource(const std::string& text, const std::string& where) {
  if (text == "pose") return ObbSource::kPose;
  if (text == "pixels") return ObbSource::kPixels;
  throw Error(where + ": must be pose or pixels, got \"" + text + "\"");
}

namespace {

std::string resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

// "cfg.yaml: grid.spacing_m", the shape YamlMap uses for file-level keys.
std::string key(const std::string& where, const std::string& field) {
  return where + ": " + field;
}

}  // namespace

void DatasetConfig::validate(const std::string& where) const {
  const GridSpec& g = grid;
  require(std::isfinite(g.spacing_m) && g.spacing_m > 0.0,
          key(where, "grid.spacing_m") + ": must be > 0, got " + formatNumber(g.spacing_m));
  require(std::isfinite(g.min_distance_m) && g.min_distance_m >= 0.0,
          key(where, "grid.min_distance_m") + ": must be >= 0, got " + formatNumber(g.min_distance_m));
  if (g.max_distance_m) {
    require(std::isfinite(*g.max_distance_m) && *g.max_distance_m > 0.0,
            key(where, "grid.max_distance_m") + ": must be > 0, got " + formatNumber(*g.max_distance_m));
    require(*g.max_distance_m >= g.min_distance_m,
            key(where, "grid.max_distance_m") + ": must be >= grid.min_distance_m (" + formatNumber(g.min_distance_m) +
                "), got " + formatNumber(*g.max_distance_m));
    // Guard against grids nobody means to render (a typo in spacing or distance).
    const double n = 2.0 * *g.max_distance_m / g.spacing_m + 1.0;
    require(n * n <= 4e6, key(where, "grid") + ": max_distance_m / spacing_m gives more than 4 million grid points");
  }
  require(!g.altitudes_m.empty(), key(where, "grid.altitudes_m") + ": needs at least one altitude");
  for (size_t i = 0; i < g.altitudes_m.size(); ++i) {
    const std::string at = key(where, "grid.altitudes_m[" + std::to_string(i) + "]");
    require(std::isfinite(g.altitudes_m[i]) && g.altitudes_m[i] > 0.0 && g.altitudes_m[i] <= 1000.0,
            at + ": must be in (0, 1000], got " + formatNumber(g.altitudes_m[i]));
    for (size_t k = 0; k < i; ++k)  // (the same poses twice, under two names)
      require(g.altitudes_m[k] != g.altitudes_m[i], at + ": " + formatNumber(g.altitudes_m[i]) + " given twice");
  }
  require(!g.view_offsets_rad.empty(), key(where, "grid.view_offsets_deg") + ": needs at least one view");
  for (size_t i = 0; i < g.view_offsets_rad.size(); ++i) {
    const std::string at = key(where, "grid.view_offsets_deg[" + std::to_string(i) + "]");
    require(std::isfinite(g.view_offsets_rad[i]) && std::abs(g.view_offsets_rad[i]) < kPi,
            at + ": must be in (-180, 180), got " + formatNumber(radToDeg(g.view_offsets_rad[i])));
    for (size_t k = 0; k < i; ++k)
      require(g.view_offsets_rad[k] != g.view_offsets_rad[i],
              at + ": " + formatNumber(radToDeg(g.view_offsets_rad[i])) + " given twice");
  }
  require(std::isfinite(g.vehicle_radius_m) && g.vehicle_radius_m >= 0.0 && g.vehicle_radius_m <= 50.0,
          key(where, "grid.vehicle_radius_m") + ": must be in [0, 50], got " + formatNumber(g.vehicle_radius_m));

  const JitterSpec& j = jitter;
  require(std::isfinite(j.position_m) && j.position_m >= 0.0,
          key(where, "jitter.position_m") + ": must be >= 0, got " + formatNumber(j.position_m));
  require(std::isfinite(j.yaw_rad) && j.yaw_rad >= 0.0 && j.yaw_rad <= kPi,
          key(where, "jitter.yaw_deg") + ": must be in [0, 180], got " + formatNumber(radToDeg(j.yaw_rad)));
  require(std::isfinite(j.altitude_m) && j.altitude_m >= 0.0,
          key(where, "jitter.altitude_m") + ": must be >= 0, got " + formatNumber(j.altitude_m));
  require(std::isfinite(j.tilt_rad) && j.tilt_rad >= 0.0 && j.tilt_rad < kPi / 2,
          key(where, "jitter.tilt_deg") + ": must be in [0, 90), got " + formatNumber(radToDeg(j.tilt_rad)));

  require(std::isfinite(none.ratio) && none.ratio >= 0.0 && none.ratio <= 100.0,
          key(where, "none.ratio") + ": must be in [0, 100], got " + formatNumber(none.ratio));
  if (none.per_split)
    for (int s = 0; s < kNumSplits; ++s)
      require((*none.per_split)[size_t(s)] >= 0 && (*none.per_split)[size_t(s)] <= 10'000'000,
              key(where, std::string("none.") + splitName(Split(s))) + ": must be in [0, 1e7]");

  double sum = 0.0;
  for (int s = 0; s < kNumSplits; ++s) {
    const double v = splits.share[size_t(s)];
    require(std::isfinite(v) && v >= 0.0 && v <= 1.0,
            key(where, std::string("splits.") + splitName(Split(s))) + ": must be in [0, 1], got " + formatNumber(v));
    sum += v;
  }
  require(std::abs(sum - 1.0) < 1e-9,
          key(where, "splits") + ": train + val + test must be 1, got " + formatNumber(sum));
  require(splits.share[0] > 0.0, key(where, "splits.train") + ": must be > 0");
  require(std::isfinite(splits.block_m) && splits.block_m >= 0.0 && splits.block_m <= 1e4,
          key(where, "splits.block_m") + ": must be in [0, 1e4], got " + formatNumber(splits.block_m));

  require(labels.min_visible_pixels >= 1,
          key(where, "labels.min_visible_pixels") + ": must be >= 1, got " + std::to_string(labels.min_visible_pixels));
  require(std::isfinite(labels.min_visible_fraction) && labels.min_visible_fraction > 0.0 &&
              labels.min_visible_fraction <= 1.0,
          key(where, "labels.min_visible_fraction") + ": must be in (0, 1], got " +
              formatNumber(labels.min_visible_fraction));

  require(output.previews >= 0 && output.previews <= 100000,
          key(where, "output.previews") + ": must be in [0, 100000], got " + std::to_string(output.previews));
  require(output.png.compression_level >= 0 && output.png.compression_level <= 9,
          key(where, "output.png_level") + ": must be in [0, 9], got " + std::to_string(output.png.compression_level));
  require(!scene_path.empty(), key(where, "scene") + ": required key is missing");
}

void DatasetConfig::validateAgainst(const Scene& scene, const SonarConfig& sonar, const std::string& where) const {
  validate(where);
  require(!scene.assets.empty(), key(where, "scene") + ": " + scene_path + " has no assets to render");
  for (size_t i = 0; i < assets.size(); ++i) {
    bool found = false;
    for (const auto& a : scene.assets) found = found || a.spec.name == assets[i];
    if (!found) {
      std::string names;
      for (const auto& a : scene.assets) names += (names.empty() ? "" : ", ") + a.spec.name;
      throw Error(key(where, "assets[" + std::to_string(i) + "]") + ": no asset \"" + assets[i] + "\" in " +
                  scene_path + " (it has " + names + ")");
    }
    for (size_t k = 0; k < i; ++k)
      require(assets[k] != assets[i],
              key(where, "assets[" + std::to_string(i) + "]") + ": duplicate asset \"" + assets[i] + "\"");
  }
  const double max_d = grid.maxDistance(sonar.max_range_m);
  require(max_d >= grid.min_distance_m, key(where, "grid.min_distance_m") + ": " + formatNumber(grid.min_distance_m) +
                                            " exceeds the annulus' outer radius " + formatNumber(max_d) + " m");
  const double n = 2.0 * max_d / grid.spacing_m + 1.0;
  require(n * n <= 4e6, key(where, "grid") + ": max distance / spacing_m gives more than 4 million grid points");
}

std::vector<size_t> DatasetConfig::selectedAssets(const Scene& scene) const {
  std::vector<size_t> out;
  for (size_t j = 0; j < scene.assets.size(); ++j)
    if (assets.empty() || std::find(assets.begin(), assets.end(), scene.assets[j].spec.name) != assets.end())
      out.push_back(j);
  return out;
}

nlohmann::json DatasetConfig::toJson(const SonarConfig& sonar) const {
  nlohmann::json views = nlohmann::json::array();
  for (double v : grid.view_offsets_rad) views.push_back(radToDeg(v));
  nlohmann::json none_j = {{"ratio", none.ratio}};
  if (none.per_split)
    none_j = {{"train", (*none.per_split)[0]}, {"val", (*none.per_split)[1]}, {"test", (*none.per_split)[2]}};
  return {
      {"scene", scene_path},
      {"sonar", sonar_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(sonar_path)},
      {"assets", assets},
      {"seed", seed},
      {"grid",
       {{"spacing_m", grid.spacing_m},
        {"min_distance_m", grid.min_distance_m},
        {"max_distance_m", grid.maxDistance(sonar.max_range_m)},
        {"altitudes_m", grid.altitudes_m},
        {"view_offsets_deg", views},
        {"vehicle_radius_m", grid.vehicle_radius_m}}},
      {"jitter",
       {{"position_m", jitter.position_m},
        {"yaw_deg", radToDeg(jitter.yaw_rad)},
        {"altitude_m", jitter.altitude_m},
        {"tilt_deg", radToDeg(jitter.tilt_rad)}}},
      {"none", none_j},
      {"splits",
       {{"train", splits.share[0]}, {"val", splits.share[1]}, {"test", splits.share[2]}, {"block_m", splits.block_m}}},
      {"labels",
       {{"obb_source", obbSourceName(labels.obb_source)},
        {"min_visible_pixels", labels.min_visible_pixels},
        {"min_visible_fraction", labels.min_visible_fraction},
        {"keep_empty_views", labels.keep_empty_views}}},
      {"output",
       {{"previews", output.previews},
        {"dota", output.dota},
        {"png_level", output.png.compression_level},
        {"png_rle", output.png.fast_strategy}}}};
}

DatasetConfig parseDatasetConfig(const YAML::Node& node, const std::string& where, const std::string& base_dir) {
  DatasetConfig c;
  YamlMap top(node, where);
  c.scene_path = resolve(base_dir, top.string("scene"));
  c.sonar_path = resolve(base_dir, top.string("sonar", ""));
  if (top.has("assets")) {
    const YAML::Node list = top.child("assets");
    if (!list.IsSequence()) throw Error(top.where("assets") + ": expected a list of asset names");
    if (list.size() == 0) throw Error(top.where("assets") + ": empty list (leave the key out for every asset)");
    for (size_t i = 0; i < list.size(); ++i) {
      if (!list[i].IsScalar()) throw Error(top.where("assets") + "[" + std::to_string(i) + "]: expected a name");
      c.assets.push_back(list[i].Scalar());
    }
  }
  c.seed = static_cast<uint64_t>(top.integer("seed", static_cast<long>(c.seed)));

  if (top.has("grid")) {
    YamlMap m(top.child("grid"), top.where("grid"));
    GridSpec& g = c.grid;
    g.spacing_m = m.number("spacing_m", g.spacing_m);
    g.min_distance_m = m.number("min_distance_m", g.min_distance_m);
    if (m.has("max_distance_m")) g.max_distance_m = m.number("max_distance_m");
    if (m.has("altitudes_m")) {
      // One number or a list.
      const YAML::Node a = m.child("altitudes_m");
      g.altitudes_m =
          a.IsScalar() ? std::vector<double>{yamlNumber(a, m.where("altitudes_m"))} : m.numbers("altitudes_m");
    }
    if (m.has("view_offsets_deg")) {
      g.view_offsets_rad.clear();
      for (double d : m.numbers("view_offsets_deg")) g.view_offsets_rad.push_back(degToRad(d));
    }
    g.vehicle_radius_m = m.number("vehicle_radius_m", g.vehicle_radius_m);
    m.finish();
  }
  if (top.has("jitter")) {
    YamlMap m(top.child("jitter"), top.where("jitter"));
    JitterSpec& j = c.jitter;
    j.position_m = m.number("position_m", j.position_m);
    j.yaw_rad = degToRad(m.number("yaw_deg", radToDeg(j.yaw_rad)));
    j.altitude_m = m.number("altitude_m", j.altitude_m);
    j.tilt_rad = degToRad(m.number("tilt_deg", radToDeg(j.tilt_rad)));
    m.finish();
  }
  if (top.has("none")) {
    YamlMap m(top.child("none"), top.where("none"));
    const bool counts = m.has("train") || m.has("val") || m.has("test");
    if (counts && m.has("ratio"))
      throw Error(top.where("none") + ": give either ratio or per-split counts (train, val, test), not both");
    if (counts) {
      std::array<long, kNumSplits> n{0, 0, 0};
      for (int s = 0; s < kNumSplits; ++s) n[size_t(s)] = m.integer(splitName(Split(s)), 0);
      c.none.per_split = n;
    } else {
      c.none.ratio = m.number("ratio", c.none.ratio);
    }
    m.finish();
  }
  if (top.has("splits")) {
    YamlMap m(top.child("splits"), top.where("splits"));
    for (int s = 0; s < kNumSplits; ++s)
      c.splits.share[size_t(s)] = m.number(splitName(Split(s)), c.splits.share[size_t(s)]);
    c.splits.block_m = m.number("block_m", c.splits.block_m);
    m.finish();
  }
  if (top.has("labels")) {
    YamlMap m(top.child("labels"), top.where("labels"));
    LabelSpec& l = c.labels;
    if (m.has("obb_source")) l.obb_source = parseObbSource(m.string("obb_source"), m.where("obb_source"));
    if (m.has("min_visible_pixels")) {
      l.min_visible_pixels = m.integer("min_visible_pixels", l.min_visible_pixels);
      require(l.min_visible_pixels >= 1, m.where("min_visible_pixels") + ": must be >= 1");
    }
    l.min_visible_fraction = m.number("min_visible_fraction", l.min_visible_fraction);
    l.keep_empty_views = m.boolean("keep_empty_views", l.keep_empty_views);
    m.finish();
  }
  if (top.has("output")) {
    YamlMap m(top.child("output"), top.where("output"));
    OutputSpec& o = c.output;
    const long previews = m.integer("previews", o.previews);
    require(previews <= 100000, m.where("previews") + ": must be <= 100000");
    o.previews = int(previews);
    o.dota = m.boolean("dota", o.dota);
    const long level = m.integer("png_level", o.png.compression_level);
    require(level <= 9, m.where("png_level") + ": must be in [0, 9], got " + std::to_string(level));
    o.png.compression_level = int(level);
    o.png.fast_strategy = m.boolean("png_rle", o.png.fast_strategy);
    m.finish();
  }
  top.finish();
  c.validate(where.back() == ':' ? where.substr(0, where.size() - 1) : where);
  return c;
}

DatasetConfig loadDatasetConfig(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  const std::string base = fs::path(path).parent_path().string();
  DatasetConfig c = parseDatasetConfig(root, path + ":", base.empty() ? "." : base);
  c.source = path;
  return c;
}

}  // namespace flsim
