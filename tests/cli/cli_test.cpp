// The flsim tool end to end: bad input gives one clear error line, a non-zero exit and no
// output directory; a good render writes every file, deterministically.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../support/read_file.h"
#include "flsim/util/image_io.h"

namespace fs = std::filesystem;

namespace {

using flsim::testing::readFile;

constexpr double kPi = 3.14159265358979323846;

// An .npy file's header fields and its data bytes (format 1.0, as flsim writes it).
struct Npy {
  std::string descr, shape;
  bool fortran_order{true};
  std::string data;
};
Npy readNpy(const fs::path& path) {
  const std::string bytes = readFile(path);
  Npy n;
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) return n;
  const size_t header_len = size_t(uint8_t(bytes[8])) | size_t(uint8_t(bytes[9])) << 8;
  const std::string header = bytes.substr(10, header_len);
  const auto field = [&](const std::string& key) {
    const size_t at = header.find("'" + key + "': ");
    if (at == std::string::npos) return std::string();
    const size_t from = at + key.size() + 4;
    const size_t to = header[from] == '(' ? header.find(')', from) + 1 : header.find_first_of(",}", from);
    return header.substr(from, to - from);
  };
  n.descr = field("descr");
  n.shape = field("shape");
  n.fortran_order = field("fortran_order") != "False";
  n.data = bytes.substr(10 + header_len);
  return n;
}
template <typename T>
std::vector<T> npyValues(const Npy& n) {
  std::vector<T> v(n.data.size() / sizeof(T));
  std::memcpy(v.data(), n.data.data(), v.size() * sizeof(T));
  return v;
}

struct RunResult {
  int exit_code{-1};
  std::string out, err;
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / ("flsim_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `flsim <args>` from the source directory, capturing stdout and stderr.
  RunResult flsim(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = "cd " + quote(FLSIM_SOURCE_DIR) + " && " + quote(FLSIM_BINARY) + " " + args + " >" +
                            quote(out.string()) + " 2>" + quote(err.string());
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = readFile(out);
    r.err = readFile(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream f(p);
    f << text;
    return p.string();
  }

  // Expects a failed run: non-zero exit, exactly one stderr line "flsim: error: ..." containing
  // every one of `parts`, and no output directory `out`.
  void expectOneLineError(const RunResult& r, const std::vector<std::string>& parts, const fs::path& out) {
    EXPECT_NE(r.exit_code, 0);
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.rfind("flsim: error:", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.back(), '\n') << r.err;
    for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << "'" << p << "' not in: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << out;
  }

  std::string render(const std::string& scene, const std::string& pose, const fs::path& out,
                     const std::string& extra = "") {
    return "render --scene " + quote(scene) + " --pose " + quote(pose) + " --out " + quote(out.string()) + extra;
  }

  fs::path dir_;
};

const std::string kBox = std::string(FLSIM_SOURCE_DIR) + "/tests/fixtures/meshes/box.obj";

TEST_F(Cli, MissingMesh) {
  const std::string scene =
      write("scene.yaml", "assets:\n  - {name: a, mesh: parts/no_such_mesh.obj, pose: {x: 0, y: 0}}\n");
  const fs::path out = dir_ / "out";
  expectOneLineError(flsim(render(scene, "-10,0,-26,0", out)), {"no_such_mesh.obj", "scene.yaml"}, out);
}

TEST_F(Cli, MalformedYaml) {
  const std::string scene = write("bad.yaml", "assets:\n  - {name: a, mesh: [x\n");
  const fs::path out = dir_ / "out";
  expectOneLineError(flsim(render(scene, "-10,0,-26,0", out)), {scene, "line"}, out);
}

TEST_F(Cli, UnknownKey) {
  const std::string scene =
      write("scene.yaml", "assets:\n  - {name: a, mesh: " + kBox + ", pose: {x: 0, y: 0}, colour: red}\n");
  const fs::path out = dir_ / "out";
  expectOneLineError(flsim(render(scene, "-10,0,-26,0", out)), {"assets[0].colour", scene}, out);
}

TEST_F(Cli, NanPose) {
  const fs::path out = dir_ / "out";
  expectOneLineError(flsim(render("scenes/plant.yaml", "nan,0,-26,0", out)), {"--pose", "nan"}, out);
}

TEST_F(Cli, PoseWithWrongCount) {
  const fs::path out = dir_ / "out";
  expectOneLineError(flsim(render("scenes/plant.yaml", "1,2", out)), {"--pose", "1,2"}, out);
}

TEST_F(Cli, PoseNotANumber) {
  const fs::path out = dir_ / "out";
  expectOneLineError(flsim(render("scenes/plant.yaml", "1,2,abc,4", out)), {"--pose", "abc"}, out);
}

TEST_F(Cli, SonarFovTooWide) {
  const std::string sonar = write("sonar.yaml", "horizontal_fov_deg: 180\n");
  const fs::path out = dir_ / "out";
  expectOneLineError(flsim(render("scenes/plant.yaml", "-10,0,-26,0", out, " --sonar " + quote(sonar))),
                     {"horizontal_fov_deg", "180", sonar}, out);
}

TEST_F(Cli, SonarNegativeRange) {
  const std::string sonar = write("sonar.yaml", "max_range_m: -5\n");
  const fs::path out = dir_ / "out";
  expectOneLineError(flsim(render("scenes/plant.yaml", "-10,0,-26,0", out, " --sonar " + quote(sonar))),
                     {"max_range_m", "-5", sonar}, out);
}

TEST_F(Cli, OutUnderRegularFile) {
  const std::string file = write("plain.txt", "I am a file\n");
  const fs::path out = fs::path(file) / "out";
  expectOneLineError(flsim(render("scenes/plant.yaml", "-10,-4,-26,20", out)), {out.string()}, out);
  EXPECT_EQ(readFile(file), "I am a file\n");
  // Nothing else appeared beside the file either.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"plain.txt"});
}

TEST_F(Cli, GoodRenderWritesEverything) {
  const fs::path out = dir_ / "frame";
  const RunResult r = flsim(render("scenes/plant.yaml", "-10,-4,-26,20", out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  for (const char* f : {"fan.png", "polar.png", "fan_instances.png", "polar_intensity.npy", "frame.json"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  // No staging or temporary files are left anywhere.
  for (const auto& e : fs::recursive_directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find("staging"), std::string::npos) << e.path();
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << e.path();
  }
  EXPECT_EQ(readFile(out / "fan.png").substr(1, 3), "PNG");
  EXPECT_EQ(readFile(out / "polar_intensity.npy").substr(1, 5), "NUMPY");

  const nlohmann::json j = nlohmann::json::parse(readFile(out / "frame.json"));
  for (const char* key : {"vehicle_pose", "sonar_pose"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    const auto& p = j[key];
    for (const char* k : {"x", "y", "z", "roll", "pitch", "yaw"}) EXPECT_TRUE(p[k].is_number()) << key << "." << k;
    ASSERT_TRUE(p["matrix"].is_array());
    ASSERT_EQ(p["matrix"].size(), 4u);
    for (const auto& row : p["matrix"]) ASSERT_EQ(row.size(), 4u);
    EXPECT_DOUBLE_EQ(p["matrix"][3][3].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(p["matrix"][3][0].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(p["matrix"][0][3].get<double>(), p["x"].get<double>());
    EXPECT_DOUBLE_EQ(p["matrix"][2][3].get<double>(), p["z"].get<double>());
  }
  const auto& vp = j["vehicle_pose"];
  EXPECT_DOUBLE_EQ(vp["x"].get<double>(), -10.0);
  EXPECT_DOUBLE_EQ(vp["y"].get<double>(), -4.0);
  EXPECT_DOUBLE_EQ(vp["z"].get<double>(), -26.0);
  EXPECT_NEAR(vp["yaw"].get<double>(), 20.0 * kPi / 180.0, 1e-12);  // radians
  // The sonar is 0.5 m ahead of the vehicle along its yaw, tilted 10 deg down.
  const auto& sp = j["sonar_pose"];
  EXPECT_NEAR(sp["x"].get<double>(), -10.0 + 0.5 * std::cos(20.0 * kPi / 180.0), 1e-9);
  EXPECT_NEAR(sp["y"].get<double>(), -4.0 + 0.5 * std::sin(20.0 * kPi / 180.0), 1e-9);
  EXPECT_NEAR(sp["z"].get<double>(), -26.0, 1e-9);
  EXPECT_NEAR(sp["pitch"].get<double>(), 10.0 * kPi / 180.0, 1e-9);
  EXPECT_NEAR(sp["yaw"].get<double>(), 20.0 * kPi / 180.0, 1e-9);

  ASSERT_TRUE(j["sonar_config"].is_object());
  EXPECT_DOUBLE_EQ(j["sonar_config"]["max_range_m"].get<double>(), 20.0);
  EXPECT_EQ(j["sonar_config"]["num_beams"].get<int>(), 512);
  EXPECT_EQ(j["range_bins"].get<int>(), 512);
  EXPECT_DOUBLE_EQ(j["sound_speed_mps"].get<double>(), 1500.0);  // plant.yaml's water
  EXPECT_GT(j["absorption_db_per_m"].get<double>(), 0.0);

  const auto& assets = j["assets"];
  ASSERT_TRUE(assets.is_array());
  ASSERT_EQ(assets.size(), 4u);
  const char* names[] = {"manifold", "wellhead", "protection_cover", "plet"};
  for (size_t i = 0; i < 4; ++i) {
    const auto& a = assets[i];
    EXPECT_EQ(a["name"].get<std::string>(), names[i]);
    EXPECT_TRUE(a["class"].is_string());
    EXPECT_EQ(a["instance_id"].get<int>(), int(2 + i));
    EXPECT_TRUE(a["visible_pixels"].is_number_integer());
    EXPECT_GE(a["visible_pixels"].get<long>(), 0);
    const auto& o = a["obb_pose"];
    ASSERT_TRUE(o.is_object()) << names[i];
    ASSERT_EQ(o["center"].size(), 2u);
    EXPECT_TRUE(o["angle"].is_number());
    ASSERT_EQ(o["size"].size(), 2u);
    ASSERT_EQ(o["corners"].size(), 4u);
    for (const auto& c : o["corners"]) EXPECT_EQ(c.size(), 2u);
  }
  // The manifold is ~10 m ahead, near the boresight: clearly visible, its box near mid-image.
  EXPECT_GT(assets[0]["visible_pixels"].get<long>(), 100);
  const double u = assets[0]["obb_pose"]["center"][0].get<double>();
  const double v = assets[0]["obb_pose"]["center"][1].get<double>();
  EXPECT_GT(u, 150.0);
  EXPECT_LT(u, 290.0);
  EXPECT_GT(v, 100.0);
  EXPECT_LT(v, 400.0);
  // The far assets (~100 m away) are out of a 20 m sonar's view.
  EXPECT_EQ(assets[2]["visible_pixels"].get<long>(), 0);
  EXPECT_EQ(assets[3]["visible_pixels"].get<long>(), 0);
}

// frame.json's sonar_config is a sonar file: given back as --sonar (JSON is YAML), it renders
// the same frame, for sonars other than the default too (angles pass through degrees and back).
TEST_F(Cli, FrameJsonSonarConfigRendersTheSameFrame) {
  const std::string sonars[] = {
      "num_beams: 256\nmax_range_m: 15\nbearing_spacing: sine\nimaging: {speckle: rayleigh, gamma: 0.8}\n",
      "num_beams: 16\nbearings_deg: [-59, -52, -44, -35, -26, -18, -11, -4, 3, 10, 17, 25, 34, 43, 51, 58.5]\n"
      "mount: {x_m: 0.3, z_m: -0.1, tilt_deg: 12.5, yaw_deg: 3, roll_deg: 1.5}\nimaging: {azimuth_beamwidth_deg: 7}\n"};
  for (size_t i = 0; i < 2; ++i) {
    const fs::path first = dir_ / ("first" + std::to_string(i)), second = dir_ / ("second" + std::to_string(i));
    const std::string sonar = write("sonar" + std::to_string(i) + ".yaml", sonars[i]);
    RunResult r = flsim(render("scenes/plant.yaml", "-10,-4,-26,20", first, " --sonar " + quote(sonar)));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(readFile(first / "frame.json"));
    const std::string again = write("again" + std::to_string(i) + ".json", j["sonar_config"].dump(2));
    r = flsim(render("scenes/plant.yaml", "-10,-4,-26,20", second, " --sonar " + quote(again)));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json k = nlohmann::json::parse(readFile(second / "frame.json"));
    EXPECT_EQ(k["sonar_config"], j["sonar_config"]) << i;
    EXPECT_EQ(k["bearings_rad"], j["bearings_rad"]) << i;
    EXPECT_EQ(k["sonar_pose"], j["sonar_pose"]) << i;
    for (const char* f : {"fan.png", "polar.png", "fan_instances.png", "polar_intensity.npy"})
      EXPECT_EQ(readFile(second / f), readFile(first / f)) << i << " " << f;
  }
  // The range bins follow the range: 15 m in bins of 15/512 m.
  const nlohmann::json j = nlohmann::json::parse(readFile(dir_ / "first0" / "frame.json"));
  EXPECT_EQ(j["range_bins"].get<int>(), 512);
  EXPECT_DOUBLE_EQ(j["sonar_config"]["range_resolution_m"].get<double>(), 15.0 / 512.0);
  EXPECT_EQ(j["sonar_config"]["num_beams"].get<int>(), 256);
}

// The files hold what the README says: images of the stated sizes and depths, float32 and
// uint16 arrays of the polar and fan shapes in C order, and ground truth that agrees across
// them (an id where, and only where, there is a range; the manifold's pixels as frame.json
// counts them).
TEST_F(Cli, RenderOutputsHoldWhatTheyClaim) {
  const fs::path out = dir_ / "frame";
  const RunResult r = flsim(render("scenes/plant.yaml", "-10,-4,-26,20", out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat fan = flsim::readImage(out / "fan.png"), polar = flsim::readImage(out / "polar.png");
  const cv::Mat fan_ids = flsim::readImage(out / "fan_instances.png");
  const cv::Mat polar_ids = flsim::readImage(out / "polar_instances.png");
  EXPECT_EQ(fan.type(), CV_8UC1);
  EXPECT_EQ(fan.cols, 440);
  EXPECT_EQ(fan.rows, 512);
  EXPECT_EQ(polar.type(), CV_8UC1);
  EXPECT_EQ(polar.cols, 512);  // one column per beam
  EXPECT_EQ(polar.rows, 512);  // one row per range bin
  ASSERT_EQ(fan_ids.type(), CV_16UC1);
  ASSERT_EQ(polar_ids.type(), CV_16UC1);
  ASSERT_EQ(fan_ids.size(), fan.size());

  const Npy intensity = readNpy(out / "polar_intensity.npy"), polar_range = readNpy(out / "polar_range.npy");
  const Npy polar_inst = readNpy(out / "polar_instances.npy"), fan_range = readNpy(out / "fan_range.npy");
  for (const Npy* n : {&intensity, &polar_range, &polar_inst}) {
    EXPECT_EQ(n->shape, "(512, 512)");
    EXPECT_FALSE(n->fortran_order);
  }
  EXPECT_EQ(fan_range.shape, "(512, 440)");
  EXPECT_EQ(intensity.descr, "'<f4'");
  EXPECT_EQ(polar_range.descr, "'<f4'");
  EXPECT_EQ(fan_range.descr, "'<f4'");
  EXPECT_EQ(polar_inst.descr, "'<u2'");
  ASSERT_EQ(intensity.data.size(), 512u * 512u * 4u);
  ASSERT_EQ(fan_range.data.size(), 512u * 440u * 4u);
  ASSERT_EQ(polar_inst.data.size(), 512u * 512u * 2u);

  // Intensities: finite, non-negative, with an echo somewhere.
  const std::vector<float> I = npyValues<float>(intensity);
  EXPECT_TRUE(std::all_of(I.begin(), I.end(), [](float x) { return std::isfinite(x) && x >= 0.0f; }));
  EXPECT_GT(*std::max_element(I.begin(), I.end()), 0.0f);
  // The fan's ids and ranges agree: a range in (min range, max range) where there is an id, 0
  // where there is none; and the ids are the seabed's and the assets'.
  const std::vector<float> fr = npyValues<float>(fan_range);
  long manifold = 0, seabed = 0, mismatched = 0;
  for (int v = 0; v < fan_ids.rows; ++v)
    for (int u = 0; u < fan_ids.cols; ++u) {
      const uint16_t id = fan_ids.at<uint16_t>(v, u);
      const float range = fr[size_t(v) * 440 + size_t(u)];
      EXPECT_LE(id, 5);
      manifold += id == 2;
      seabed += id == 1;
      mismatched += id == 0 ? range != 0.0f : !(range >= 0.2f && range < 20.0f);
    }
  EXPECT_EQ(mismatched, 0);
  EXPECT_GT(seabed, 10000);
  const nlohmann::json j = nlohmann::json::parse(readFile(out / "frame.json"));
  EXPECT_EQ(manifold, j["assets"][0]["visible_pixels"].get<long>());
  EXPECT_GT(manifold, 100);
  // The polar ids in the PNG and in the .npy are the same array ([bin][beam] in the image, far
  // range at the top; [beam][bin] in the .npy).
  const std::vector<uint16_t> pi = npyValues<uint16_t>(polar_inst);
  long differ = 0;
  for (int b = 0; b < 512; ++b)
    for (int k = 0; k < 512; ++k) differ += polar_ids.at<uint16_t>(511 - k, 511 - b) != pi[size_t(b) * 512 + size_t(k)];
  EXPECT_EQ(differ, 0);
}

// validate-projection reports every target and a summary that follows from them.
TEST_F(Cli, ValidateProjectionReportsEveryTarget) {
  const fs::path json = dir_ / "validation.json";
  const RunResult r = flsim("validate-projection --ranges 2 --azimuths 3 --json " + quote(json.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("PASS"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(readFile(json));
  ASSERT_EQ(j["targets"].size(), 6u);
  std::vector<double> errors;
  for (const auto& t : j["targets"]) {
    ASSERT_EQ(t["expected_px"].size(), 2u);
    ASSERT_EQ(t["measured_px"].size(), 2u);
    EXPECT_GT(t["pixels"].get<long>(), 0);
    const double du = t["measured_px"][0].get<double>() - t["expected_px"][0].get<double>();
    const double dv = t["measured_px"][1].get<double>() - t["expected_px"][1].get<double>();
    EXPECT_NEAR(t["error_px"].get<double>(), std::hypot(du, dv), 1e-9);
    errors.push_back(t["error_px"].get<double>());
  }
  std::sort(errors.begin(), errors.end());
  const auto& s = j["summary"];
  EXPECT_EQ(s["count"].get<int>(), 6);
  EXPECT_EQ(s["missed"].get<int>(), 0);
  EXPECT_NEAR(s["max_error_px"].get<double>(), errors.back(), 1e-12);
  EXPECT_NEAR(s["median_error_px"].get<double>(), 0.5 * (errors[2] + errors[3]), 1e-12);
  EXPECT_LE(s["median_error_px"].get<double>(), 0.5);
  EXPECT_LE(s["max_error_px"].get<double>(), 1.5);
  EXPECT_TRUE(s["pass"].get<bool>());
}

// A target that gives no echo fails validate-projection with one line; its report holds no
// made-up error for it (null), and the summary counts it.
TEST_F(Cli, ValidateProjectionFailsOnATargetWithoutEcho) {
  const fs::path json = dir_ / "validation.json";
  const RunResult r =
      flsim("validate-projection --ranges 1 --azimuths 2 --target-radius-m 0.0001 --json " + quote(json.string()));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.err,
            "flsim: error: validate-projection: 2 of 2 targets gave no echo near where the projection puts them\n");
  const nlohmann::json j = nlohmann::json::parse(readFile(json));
  ASSERT_EQ(j["targets"].size(), 2u);
  for (const auto& t : j["targets"]) {
    EXPECT_TRUE(t["error_px"].is_null());
    EXPECT_TRUE(t["measured_px"].is_null());
    EXPECT_EQ(t["pixels"].get<long>(), 0);
  }
  EXPECT_EQ(j["summary"]["missed"].get<int>(), 2);
  EXPECT_TRUE(j["summary"]["median_error_px"].is_null());
  EXPECT_TRUE(j["summary"]["max_error_px"].is_null());
  EXPECT_FALSE(j["summary"]["pass"].get<bool>());
  const RunResult bad = flsim("validate-projection --target-radius-m 0");
  expectOneLineError(bad, {"--target-radius-m", "0"}, dir_ / "none");
}

// Above its tolerance validate-projection fails with one line, and its report says why.
TEST_F(Cli, ValidateProjectionFailsAboveItsTolerance) {
  const fs::path json = dir_ / "validation.json";
  const RunResult r =
      flsim("validate-projection --ranges 2 --azimuths 3 --max-px 0.000001 --json " + quote(json.string()));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.err, "flsim: error: validate-projection: errors above tolerance\n");
  EXPECT_NE(r.out.find("FAIL"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(readFile(json));
  EXPECT_FALSE(j["summary"]["pass"].get<bool>());
  EXPECT_GT(j["summary"]["max_error_px"].get<double>(), 0.000001);
  EXPECT_DOUBLE_EQ(j["summary"]["tolerance_max_px"].get<double>(), 0.000001);
}

TEST_F(Cli, RenderIsDeterministic) {
  const fs::path a = dir_ / "a", b = dir_ / "b";
  ASSERT_EQ(flsim(render("scenes/plant.yaml", "-10,-4,-26,20", a)).exit_code, 0);
  ASSERT_EQ(flsim(render("scenes/plant.yaml", "-10,-4,-26,20", b)).exit_code, 0);
  const std::string fa = readFile(a / "fan.png");
  EXPECT_GT(fa.size(), 1000u);
  EXPECT_TRUE(fa == readFile(b / "fan.png"));
  EXPECT_TRUE(readFile(a / "polar_intensity.npy") == readFile(b / "polar_intensity.npy"));
}

TEST_F(Cli, SeedChangesTheImage) {
  // The determinism test above could pass with a constant image; a different seed must differ.
  const fs::path a = dir_ / "a", b = dir_ / "b";
  ASSERT_EQ(flsim(render("scenes/plant.yaml", "-10,-4,-26,20", a, " --seed 1")).exit_code, 0);
  ASSERT_EQ(flsim(render("scenes/plant.yaml", "-10,-4,-26,20", b, " --seed 2")).exit_code, 0);
  EXPECT_FALSE(readFile(a / "fan.png") == readFile(b / "fan.png"));
}

TEST_F(Cli, ThreadCountDoesNotChangeTheResult) {
  const fs::path one = dir_ / "one", two = dir_ / "two";
  const RunResult r1 = flsim("--threads 1 " + render("scenes/plant.yaml", "-10,-4,-26,20", one));
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const RunResult r2 = flsim("--threads 2 " + render("scenes/plant.yaml", "-10,-4,-26,20", two));
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_TRUE(readFile(one / "fan.png") == readFile(two / "fan.png"));
  EXPECT_TRUE(readFile(one / "polar_intensity.npy") == readFile(two / "polar_intensity.npy"));
}

// A render whose files cannot all go into an existing directory (here a folder is in the way of
// polar.png) changes nothing there: none of the files that could go in are left behind.
TEST_F(Cli, RenderIntoExistingDirectoryThatCannotTakeAFileChangesNothing) {
  const fs::path out = dir_ / "existing";
  fs::create_directories(out / "polar.png");
  write("existing/fan.png", "old fan");
  const RunResult r = flsim(render("scenes/plant.yaml", "-10,-4,-26,20", out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find((out / "polar.png").string()), std::string::npos) << r.err;
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(out)) names.insert(fs::relative(e.path(), out).string());
  EXPECT_EQ(names, (std::set<std::string>{"fan.png", "polar.png"}));
  EXPECT_EQ(readFile(out / "fan.png"), "old fan");
}

// Bad flags are bad input like any other: one line naming the flag, exit code 2.
TEST_F(Cli, BadFlagsGiveOneLineAndExitCode2) {
  const fs::path out = dir_ / "out";
  const std::string good = render("scenes/plant.yaml", "-10,-4,-26,20", out);
  const struct {
    std::string args;
    std::vector<std::string> parts;
  } cases[] = {
      {good + " --seed abc", {"--seed", "abc", "flsim render --help"}},
      {good + " --seed -1", {"--seed", "-1"}},                                      // was taken as 2^64 - 1
      {good + " --seed 18446744073709551616", {"--seed", "18446744073709551616"}},  // 2^64
      {"eval --runs -5 --out " + quote(out.string()), {"--runs", "-5"}},            // was ignored
      {"mission --mission scenes/mission1.yaml --out " + quote(out.string()) + " --particles -1", {"--particles"}},
      {"validate-projection --max-px nan", {"--max-px", "nan"}},
      {"mission --mission scenes/mission1.yaml --out " + quote(out.string()) + " --mode ''", {"--mode", "empty"}},
      {"dataset merge --out ''", {"--out", "empty", "flsim dataset merge --help"}},
      {"eval --missions 1, --out " + quote(out.string()), {"--missions", "empty item", "1,"}},
      {"eval --missions-dir " + quote((dir_ / "no-such-dir").string()) + " --out " + quote(out.string()),
       {"--missions-dir", "no directory", "no-such-dir"}},
      {render("scenes/plant.yaml", "1,2,3,4,", out), {"--pose", "1,2,3,4,"}},
      {good + " --bogus", {"--bogus"}},
      {"render --scene scenes/plant.yaml --pose -10,-4,-26,20", {"--out"}},
      {"mission --mission scenes/mission1.yaml --out " + quote(out.string()) + " --seed -3", {"--seed", "-3"}},
      {"--threads 5000 render", {"--threads", "5000"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const RunResult r = flsim(c.args);
    EXPECT_EQ(r.exit_code, 2);
    expectOneLineError(r, c.parts, out);
  }
}

TEST_F(Cli, SceneThatIsAFolder) {
  const fs::path out = dir_ / "out";
  expectOneLineError(flsim(render(dir_.string(), "-10,0,-26,0", out)), {dir_.string(), "is a folder"}, out);
}

TEST_F(Cli, KeyGivenTwice) {
  const std::string scene = write("scene.yaml", "seabed: {depth_m: 30, depth_m: 40}\n");
  const fs::path out = dir_ / "out";
  expectOneLineError(flsim(render(scene, "-10,0,-26,0", out)), {scene, "seabed.depth_m", "twice"}, out);
}

TEST_F(Cli, RenderIntoExistingDirectoryKeepsOtherFiles) {
  const fs::path out = dir_ / "existing";
  fs::create_directories(out);
  write("existing/notes.txt", "keep me");
  ASSERT_EQ(flsim(render("scenes/plant.yaml", "-10,-4,-26,20", out)).exit_code, 0);
  EXPECT_EQ(readFile(out / "notes.txt"), "keep me");
  EXPECT_TRUE(fs::is_regular_file(out / "fan.png"));
}

// `flsim bench` small: every section reports, and the figures agree with each other. (20 frames,
// so a stall of the host during the few milliseconds of casting cannot make the cast look slower
// than the frame.)
TEST_F(Cli, BenchReportsEverySection) {
  const fs::path json = dir_ / "bench.json";
  const RunResult r = flsim("bench --frames 20 --rounds 1 --json " + quote(json.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json b = nlohmann::json::parse(readFile(json));
  EXPECT_EQ(b.at("scene"), "scenes/plant.yaml");
  EXPECT_EQ(b.at("rays_per_frame").get<double>(), 512.0 * 64.0);  // the Gemini 720i frame
  EXPECT_GT(b.at("raycast_hits_checksum").get<double>(), 0.0);
  const double cast_fps = b.at("bare_raycast_fps"), render_fps = b.at("render_fps");
  const double ratio = b.at("render_to_raycast_time_ratio");
  EXPECT_GT(render_fps, 0.0);
  // The full frame casts the same rays and does more: slower than the bare cast.
  EXPECT_GT(cast_fps, render_fps);
  // One round: the ratio is that round's frame time over its cast time, and so are its quartiles.
  EXPECT_NEAR(ratio, cast_fps / render_fps, 1e-9 * ratio);
  EXPECT_EQ(b.at("render_to_raycast_time_ratio_q1").get<double>(), ratio);
  EXPECT_EQ(b.at("render_to_raycast_time_ratio_q3").get<double>(), ratio);
  // In CPU time the frame costs more than the cast too (and not absurdly more: both use the cores).
  const double cpu_ratio = b.at("render_to_raycast_cpu_ratio");
  EXPECT_GT(cpu_ratio, 1.0);
  EXPECT_LT(cpu_ratio, 4.0 * ratio);
  EXPECT_NEAR(b.at("mrays_per_s").get<double>(), cast_fps * 512 * 64 * 1e-6, 1e-9 * cast_fps);
  const double stages = b.at("render_form_us").get<double>() + b.at("render_leak_us").get<double>() +
                        b.at("render_gather_us").get<double>();
  EXPECT_GT(stages, 0.0);
  EXPECT_LE(stages, 1e6 / render_fps * 1.0001);  // the stages are parts of the frame
  for (const char* key : {"dataset_images_per_s", "mission_realtime_factor", "pf_update_us"}) {
    ASSERT_TRUE(b.contains(key)) << key;
    EXPECT_GT(b.at(key).get<double>(), 0.0) << key;
  }
  // Every figure is on stdout too.
  for (const auto& [key, value] : b.items()) EXPECT_NE(r.out.find(key), std::string::npos) << key;
  // The frames' digest depends on what is rendered, not on how long it is timed.
  const std::string digest = b.at("render_output_digest");
  EXPECT_EQ(digest.size(), 16u);
  EXPECT_EQ(digest.find_first_not_of("0123456789abcdef"), std::string::npos) << digest;
  const fs::path again = dir_ / "bench_again.json";
  ASSERT_EQ(flsim("bench --frames 1 --rounds 1 --json " + quote(again.string())).exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(readFile(again)).at("render_output_digest"), digest);
}

// --only runs the named sections and no others; an unknown name fails before any work.
TEST_F(Cli, BenchOnlyRunsTheNamedSections) {
  const fs::path json = dir_ / "bench.json";
  const RunResult r = flsim("bench --only render,pf --frames 2 --rounds 1 --json " + quote(json.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json b = nlohmann::json::parse(readFile(json));
  for (const char* key : {"render_fps", "render_output_digest", "pf_update_us"}) EXPECT_TRUE(b.contains(key)) << key;
  for (const char* key : {"dataset_images_per_s", "mission_realtime_factor"}) EXPECT_FALSE(b.contains(key)) << key;
  const fs::path bad_json = dir_ / "bad.json";
  const RunResult bad = flsim("bench --only render,rendr --frames 1 --rounds 1 --json " + quote(bad_json.string()));
  expectOneLineError(bad, {"--only", "rendr"}, bad_json);
  EXPECT_EQ(bad.out, "");
}

// Over several rounds the ratio is the median of the rounds' ratios, between their quartiles.
TEST_F(Cli, BenchRatioLiesBetweenItsQuartiles) {
  const fs::path json = dir_ / "bench.json";
  const RunResult r = flsim("bench --only render --frames 2 --rounds 5 --json " + quote(json.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json b = nlohmann::json::parse(readFile(json));
  const double q1 = b.at("render_to_raycast_time_ratio_q1"), q3 = b.at("render_to_raycast_time_ratio_q3");
  const double ratio = b.at("render_to_raycast_time_ratio");
  EXPECT_GT(q1, 0.0);
  EXPECT_LE(q1, ratio);
  EXPECT_LE(ratio, q3);
}

// A destination that cannot be written fails before any work: nothing is measured or printed.
TEST_F(Cli, BenchJsonIntoMissingFolderFailsAtOnce) {
  const fs::path json = dir_ / "missing" / "bench.json";
  const RunResult r = flsim("bench --frames 1 --rounds 1 --json " + quote(json.string()));
  expectOneLineError(r, {"--json", json.string(), "does not exist"}, json);
  EXPECT_EQ(r.out, "");
}

TEST_F(Cli, BenchJsonThatIsAFolderFailsAtOnce) {
  const RunResult r = flsim("bench --frames 1 --rounds 1 --json " + quote(dir_.string()));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST_F(Cli, ValidateProjectionJsonUnderAFileFailsAtOnce) {
  const std::string file = write("plain.txt", "x");
  const fs::path json = fs::path(file) / "validation.json";
  const RunResult r = flsim("validate-projection --json " + quote(json.string()));
  expectOneLineError(r, {"--json", file, "is a file, not a folder"}, json);
  EXPECT_EQ(r.out, "");
}

TEST_F(Cli, ValidateProjectionJsonIntoMissingFolderFailsAtOnce) {
  const fs::path json = dir_ / "missing" / "validation.json";
  const RunResult r = flsim("validate-projection --json " + quote(json.string()));
  expectOneLineError(r, {"--json", json.string(), "does not exist"}, json);
  EXPECT_EQ(r.out, "");
}

}  // namespace
