#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "flsim/scene/scene.h"
#include "flsim/util/error.h"
#include "flsim/util/image_io.h"
#include "flsim/util/yaml_reader.h"

namespace fs = std::filesystem;

namespace flsim {
namespace {

std::string resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

Pose3 parsePose(const YAML::Node& node, const std::string& where, double default_z) {
  Pose3 p;
  p.z = default_z;
  if (node.IsSequence()) {
    if (node.size() != 4 && node.size() != 6)
      throw Error(where + ": expected [x, y, z, yaw_deg] or [x, y, z, yaw_deg, roll_deg, pitch_deg]");
    std::vector<double> v;
    for (size_t i = 0; i < node.size(); ++i) v.push_back(yamlNumber(node[i], where + "[" + std::to_string(i) + "]"));
    p.x = v[0], p.y = v[1], p.z = v[2], p.yaw = degToRad(v[3]);
    if (v.size() == 6) p.roll = degToRad(v[4]), p.pitch = degToRad(v[5]);
    return p;
  }
  YamlMap m(node, where);
  p.x = m.number("x");
  p.y = m.number("y");
  p.z = m.number("z", default_z);
  p.yaw = degToRad(m.number("yaw_deg", 0.0));
  p.roll = degToRad(m.number("roll_deg", 0.0));
  p.pitch = degToRad(m.number("pitch_deg", 0.0));
  m.finish();
  return p;
}

Material parseMaterial(const YAML::Node& node, const std::string& where) {
  Material mat;
  if (node.IsScalar()) {
    mat.reflectivity = yamlNumber(node, where);
  } else {
    YamlMap m(node, where);
    mat.reflectivity = m.number("reflectivity");
    mat.specular = m.number("specular", mat.specular);
    mat.roughness = m.number("roughness", mat.roughness);
    m.finish();
  }
  mat.validate(where);
  return mat;
}

}  // namespace

SceneDescription parseSceneDescription(const YAML::Node& root, const std::string& where, const std::string& base_dir) {
  SceneDescription d;
  YamlMap top(root, where);
  if (top.has("name")) top.string("name");

  SeabedSpec& sb = d.seabed;
  if (top.has("seabed")) {
    YamlMap m(top.child("seabed"), top.where("seabed"));
    sb.depth_m = m.number("depth_m", sb.depth_m);
    sb.reflectivity = m.number("reflectivity", sb.reflectivity);
    sb.roughness = m.number("roughness", sb.roughness);
    sb.texture_seed = static_cast<uint64_t>(m.integer("texture_seed", static_cast<long>(sb.texture_seed)));
    if (m.has("ripples")) {
      YamlMap r(m.child("ripples"), m.where("ripples"));
      sb.ripple_wavelength_m = r.number("wavelength_m");
      sb.ripple_direction_rad = degToRad(r.number("direction_deg", 0.0));
      sb.ripple_slope = r.number("slope", sb.ripple_slope);
      require(sb.ripple_wavelength_m > 0.0,
              r.where("wavelength_m") + ": must be > 0, got " + formatNumber(sb.ripple_wavelength_m));
      require(sb.ripple_slope >= 0.0 && sb.ripple_slope < 2.0,
              r.where("slope") + ": must be in [0, 2), got " + formatNumber(sb.ripple_slope));
      r.finish();
    }
    if (m.has("heightmap")) {
      YamlMap h(m.child("heightmap"), m.where("heightmap"));
      sb.heightmap = resolve(base_dir, h.string("file"));
      sb.heightmap_resolution_m = h.number("resolution_m");
      sb.heightmap_height_m = h.number("height_m");
      if (h.has("origin_m")) {
        const auto o = h.numbers("origin_m", 2);
        sb.heightmap_origin_m = Vector2(o[0], o[1]);
      }
      require(sb.heightmap_resolution_m > 0.0,
              h.where("resolution_m") + ": must be > 0, got " + formatNumber(sb.heightmap_resolution_m));
      require(sb.heightmap_height_m >= 0.0,
              h.where("height_m") + ": must be >= 0, got " + formatNumber(sb.heightmap_height_m));
      h.finish();
    }
    m.finish();
    require(sb.depth_m > 0.0, m.where("depth_m") + ": must be > 0, got " + formatNumber(sb.depth_m));
    require(sb.reflectivity > 0.0 && sb.reflectivity <= 1.0,
            m.where("reflectivity") + ": must be in (0, 1], got " + formatNumber(sb.reflectivity));
    require(sb.roughness >= 0.0 && sb.roughness <= 2.0,
            m.where("roughness") + ": must be in [0, 2], got " + formatNumber(sb.roughness));
  }

  WaterSpec& w = d.water;
  if (top.has("water")) {
    YamlMap m(top.child("water"), top.where("water"));
    w.sound_speed_mps = m.number("sound_speed_mps", w.sound_speed_mps);
    if (m.has("absorption_db_per_m")) w.absorption_db_per_m = m.number("absorption_db_per_m");
    w.temperature_c = m.number("temperature_c", w.temperature_c);
    w.salinity_ppt = m.number("salinity_ppt", w.salinity_ppt);
    w.ph = m.number("ph", w.ph);
    m.finish();
    require(w.sound_speed_mps >= 1300.0 && w.sound_speed_mps <= 1700.0,
            m.where("sound_speed_mps") + ": must be in [1300, 1700], got " + formatNumber(w.sound_speed_mps));
    require(!w.absorption_db_per_m || (*w.absorption_db_per_m >= 0.0 && *w.absorption_db_per_m < 10.0),
            m.where("absorption_db_per_m") + ": must be in [0, 10) dB/m, got " +
                formatNumber(w.absorption_db_per_m ? *w.absorption_db_per_m : 0.0));
    require(w.temperature_c > -3.0 && w.temperature_c < 40.0,
            m.where("temperature_c") + ": must be in (-3, 40), got " + formatNumber(w.temperature_c));
    require(w.salinity_ppt >= 0.0 && w.salinity_ppt < 50.0,
            m.where("salinity_ppt") + ": must be in [0, 50), got " + formatNumber(w.salinity_ppt));
    // Seawater lies within pH 7.5-8.5; the boric acid term is exp((pH - 8) / 0.56), so a slip
    // such as 80 would silently black out the image.
    require(w.ph >= 6.0 && w.ph <= 9.0, m.where("ph") + ": must be in [6, 9], got " + formatNumber(w.ph));
  }

  if (top.has("materials")) {
    const YAML::Node mats = top.child("materials");
    if (!mats.IsMap()) throw Error(top.where("materials") + ": expected a mapping name -> reflectivity");
    requireUniqueKeys(mats, top.where("materials"));
    for (const auto& kv : mats) {
      const std::string name = kv.first.Scalar();
      d.materials[name] = parseMaterial(kv.second, top.where("materials") + "." + name);
    }
  }

  if (top.has("assets")) {
    const YAML::Node list = top.child("assets");
    if (!list.IsSequence()) throw Error(top.where("assets") + ": expected a list of assets");
    for (size_t i = 0; i < list.size(); ++i) {
      YamlMap m(list[i], top.where("assets") + "[" + std::to_string(i) + "]");
      AssetSpec a;
      a.name = m.string("name");
      a.class_name = m.string("class", a.name);
      a.mesh_path = resolve(base_dir, m.string("mesh"));
      a.up_axis = m.string("up_axis", a.up_axis);
      a.pose = parsePose(m.child("pose"), m.where("pose"), -sb.depth_m);
      a.scale = m.number("scale", 1.0);
      a.material = m.string("material", "default");
      if (m.has("footprint_m")) {
        const auto f = m.numbers("footprint_m", 2);
        require(f[0] > 0.0 && f[1] > 0.0, m.where("footprint_m") + ": both extents must be > 0");
        a.footprint_m = Vector2(f[0], f[1]);
      }
      m.finish();
      require(!a.name.empty(), m.where("name") + ": must not be empty");
      require(a.scale > 0.0, m.where("scale") + ": must be > 0, got " + formatNumber(a.scale));
      require(a.up_axis == "z" || a.up_axis == "y",
              m.where("up_axis") + ": must be \"z\" or \"y\", got \"" + a.up_axis + "\"");
      if (a.material != "default" && !d.materials.count(a.material))
        throw Error(m.where("material") + ": unknown material \"" + a.material + "\"");
      for (const auto& other : d.assets)
        require(other.name != a.name, m.where("name") + ": duplicate asset name \"" + a.name + "\"");
      d.assets.push_back(std::move(a));
    }
  }
  top.finish();
  return d;
}

Scene loadScene(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  const std::string base = fs::path(path).parent_path().string();
  SceneDescription d = parseSceneDescription(root, path + ":", base.empty() ? "." : base);
  d.source = path;
  return buildScene(std::move(d));
}

void addAsset(Scene& scene, AssetSpec spec, TriangleMesh mesh, Material material) {
  AssetModel a;
  a.footprint_m =
      spec.footprint_m ? *spec.footprint_m : Vector2((mesh.max() - mesh.min()).x(), (mesh.max() - mesh.min()).y());
  a.spec = std::move(spec);
  a.mesh = std::move(mesh);
  a.material = material;
  scene.assets.push_back(std::move(a));
}

Scene buildScene(SceneDescription d) {
  Scene scene;
  const std::string where = d.source.empty() ? std::string("scene") : d.source;
  for (size_t i = 0; i < d.assets.size(); ++i) {
    const AssetSpec& spec = d.assets[i];
    TriangleMesh mesh;
    try {
      mesh = loadMesh(spec.mesh_path, spec.up_axis, spec.scale);
    } catch (const Error& e) {
      throw Error(where + ": assets[" + std::to_string(i) + "].mesh: " + e.what());
    }
    const Material mat = spec.material == "default" ? Material{} : d.materials.at(spec.material);
    addAsset(scene, spec, std::move(mesh), mat);
  }

  const SeabedSpec& sb = d.seabed;
  if (!sb.heightmap.empty()) {
    cv::Mat img;
    try {
      img = readImage(sb.heightmap);
    } catch (const Error& e) {
      throw Error(where + ": seabed.heightmap.file: " + e.what());
    }
    if (img.channels() != 1) throw Error(where + ": seabed.heightmap.file: " + sb.heightmap + ": must be a grey image");
    cv::Mat hm;
    img.convertTo(hm, CV_32F, img.depth() == CV_16U ? 1.0 / 65535.0 : 1.0 / 255.0);
    const int rows = hm.rows, cols = hm.cols;
    require(rows >= 2 && cols >= 2, where + ": seabed.heightmap.file: needs at least 2 x 2 pixels");
    TriangleMesh& relief = scene.seabed_relief;
    const double res = sb.heightmap_resolution_m;
    const double x0 = sb.heightmap_origin_m.x() - 0.5 * res * (cols - 1);
    const double y0 = sb.heightmap_origin_m.y() + 0.5 * res * (rows - 1);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)  // image rows run towards -y (north up)
        relief.vertices.emplace_back(static_cast<float>(x0 + c * res), static_cast<float>(y0 - r * res),
                                     static_cast<float>(-sb.depth_m + hm.at<float>(r, c) * sb.heightmap_height_m));
    for (int r = 0; r + 1 < rows; ++r)
      for (int c = 0; c + 1 < cols; ++c) {
        const auto i = static_cast<uint32_t>(r * cols + c);
        const auto down = static_cast<uint32_t>(i + cols);
        relief.triangles.push_back({i, down, i + 1});
        relief.triangles.push_back({i + 1, down, down + 1});
      }
  }
  scene.description = std::move(d);
  return scene;
}

size_t Scene::assetIndex(const std::string& name) const {
  for (size_t i = 0; i < assets.size(); ++i)
    if (assets[i].spec.name == name) return i;
  throw Error("scene has no asset named \"" + name + "\"");
}

TriangleMesh makeBoxMesh(double lx, double ly, double lz) {
  TriangleMesh m;
  const float x = static_cast<float>(lx / 2), y = static_cast<float>(ly / 2), z = static_cast<float>(lz);
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back((i & 1) ? x : -x, (i & 2) ? y : -y, (i & 4) ? z : 0.0f);
  // Faces as quads (a, b, c, d) counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({uint32_t(q[0]), uint32_t(q[1]), uint32_t(q[2])});
    m.triangles.push_back({uint32_t(q[0]), uint32_t(q[2]), uint32_t(q[3])});
  }
  return m;
}

TriangleMesh makeSphereMesh(double radius, int segments) {
  TriangleMesh m;
  const int rings = std::max(2, segments / 2), n = std::max(3, segments);
  m.vertices.emplace_back(0.0f, 0.0f, static_cast<float>(-radius));
  for (int i = 1; i < rings; ++i) {
    const double polar = kPi * i / rings - kPi / 2;
    for (int j = 0; j < n; ++j) {
      const double a = 2.0 * kPi * j / n;
      m.vertices.emplace_back(static_cast<float>(radius * std::cos(polar) * std::cos(a)),
                              static_cast<float>(radius * std::cos(polar) * std::sin(a)),
                              static_cast<float>(radius * std::sin(polar)));
    }
  }
  m.vertices.emplace_back(0.0f, 0.0f, static_cast<float>(radius));
  const auto ring = [&](int i, int j) { return uint32_t(1 + (i - 1) * n + (j % n)); };
  const auto top = uint32_t(m.vertices.size() - 1);
  for (int j = 0; j < n; ++j) {
    m.triangles.push_back({0, ring(1, j + 1), ring(1, j)});
    m.triangles.push_back({top, ring(rings - 1, j), ring(rings - 1, j + 1)});
    for (int i = 1; i + 1 < rings; ++i) {
      m.triangles.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  }
  return m;
}

TriangleMesh makeCylinderMesh(double radius, double height, int segments) {
  TriangleMesh m;
  const auto n = static_cast<uint32_t>(segments);
  for (uint32_t i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    const auto cx = static_cast<float>(radius * std::cos(a)), cy = static_cast<float>(radius * std::sin(a));
    m.vertices.emplace_back(cx, cy, 0.0f);
    m.vertices.emplace_back(cx, cy, static_cast<float>(height));
  }
  const auto bottom = static_cast<uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0.0f, 0.0f, 0.0f);
  m.vertices.emplace_back(0.0f, 0.0f, static_cast<float>(height));
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t j = (i + 1) % n;
    m.triangles.push_back({2 * i, 2 * j, 2 * j + 1});
    m.triangles.push_back({2 * i, 2 * j + 1, 2 * i + 1});
    m.triangles.push_back({bottom, 2 * j, 2 * i});
    m.triangles.push_back({bottom + 1, 2 * i + 1, 2 * j + 1});
  }
  return m;
}

}  // namespace flsim
