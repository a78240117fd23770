// YamlMap: strict reading that names the file and key of every error.
#include "flsim/util/yaml_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "flsim/util/error.h"

namespace flsim {
namespace {

// The message of the flsim::Error `f` throws; fails the test when it throws nothing.
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected flsim::Error";
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(YamlMap, ReadsNumbersStringsAndDefaults) {
  YamlMap m(YAML::Load("a: 1.5\nb: hello\nc: [1, 2, 3]\nd: true\n"), "test.yaml: sonar");
  EXPECT_DOUBLE_EQ(m.number("a"), 1.5);
  EXPECT_EQ(m.string("b"), "hello");
  EXPECT_EQ(m.numbers("c", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_TRUE(m.boolean("d", false));
  EXPECT_DOUBLE_EQ(m.number("missing", 7.0), 7.0);
  EXPECT_EQ(m.integer("missing_int", 12), 12);
  EXPECT_NO_THROW(m.finish());
}

TEST(YamlMap, UnknownKeyNamesKeyAndContext) {
  YamlMap m(YAML::Load("max_range_m: 20\nmax_rnage_m: 30\n"), "sonar.yaml: sonar");
  m.number("max_range_m");
  const std::string msg = errorOf([&] { m.finish(); });
  EXPECT_TRUE(contains(msg, "max_rnage_m")) << msg;
  EXPECT_TRUE(contains(msg, "sonar.yaml: sonar")) << msg;
  EXPECT_TRUE(contains(msg, "unknown")) << msg;
}

TEST(YamlMap, WhereJoinsContextAndKey) {
  YamlMap nested(YAML::Load("x: 1\n"), "plant.yaml: assets[0]");
  EXPECT_EQ(nested.where("mesh"), "plant.yaml: assets[0].mesh");
  YamlMap top(YAML::Load("x: 1\n"), "plant.yaml:");
  EXPECT_EQ(top.where("assets"), "plant.yaml: assets");
}

TEST(YamlMap, MissingRequiredKey) {
  YamlMap m(YAML::Load("a: 1\n"), "f.yaml: pose");
  const std::string msg = errorOf([&] { m.number("x"); });
  EXPECT_TRUE(contains(msg, "f.yaml: pose.x")) << msg;
  EXPECT_TRUE(contains(msg, "missing")) << msg;
  const std::string msg2 = errorOf([&] { m.string("name"); });
  EXPECT_TRUE(contains(msg2, "pose.name")) << msg2;
  const std::string msg3 = errorOf([&] { m.numbers("list"); });
  EXPECT_TRUE(contains(msg3, "pose.list")) << msg3;
}

TEST(YamlMap, NotANumber) {
  YamlMap m(YAML::Load("depth_m: deep\nlist: [1, 2]\n"), "f.yaml: seabed");
  const std::string msg = errorOf([&] { m.number("depth_m"); });
  EXPECT_TRUE(contains(msg, "seabed.depth_m")) << msg;
  EXPECT_TRUE(contains(msg, "deep")) << msg;
  const std::string msg2 = errorOf([&] { m.number("list"); });
  EXPECT_TRUE(contains(msg2, "seabed.list")) << msg2;
}

TEST(YamlMap, NanAndInfAreRejected) {
  for (const char* v : {".nan", ".NaN", ".inf", "-.inf", ".Inf"}) {
    YamlMap m(YAML::Load(std::string("x: ") + v + "\n"), "f.yaml: pose");
    const std::string msg = errorOf([&] { m.number("x"); });
    EXPECT_TRUE(contains(msg, "pose.x")) << v << ": " << msg;
    EXPECT_TRUE(contains(msg, "finite")) << v << ": " << msg;
  }
  YamlMap m(YAML::Load("v: [1, .nan]\n"), "f.yaml: m");
  const std::string msg = errorOf([&] { m.numbers("v"); });
  EXPECT_TRUE(contains(msg, "m.v[1]")) << msg;
}

TEST(YamlMap, IntegerRejectsFractionsAndNegatives) {
  {
    YamlMap m(YAML::Load("n: 1.5\n"), "f.yaml: sonar");
    const std::string msg = errorOf([&] { m.integer("n", 0); });
    EXPECT_TRUE(contains(msg, "sonar.n")) << msg;
    EXPECT_TRUE(contains(msg, "1.5")) << msg;
  }
  {
    YamlMap m(YAML::Load("n: -1\n"), "f.yaml: sonar");
    const std::string msg = errorOf([&] { m.integer("n", 0); });
    EXPECT_TRUE(contains(msg, "sonar.n")) << msg;
    EXPECT_TRUE(contains(msg, "-1")) << msg;
  }
  YamlMap ok(YAML::Load("n: 512\nz: 0\n"), "f.yaml: sonar");
  EXPECT_EQ(ok.integer("n", 0), 512);
  EXPECT_EQ(ok.integer("z", 5), 0);
}

TEST(YamlMap, NumbersChecksSize) {
  YamlMap m(YAML::Load("origin_m: [1, 2, 3]\nscalar: 4\n"), "f.yaml: heightmap");
  const std::string msg = errorOf([&] { m.numbers("origin_m", 2); });
  EXPECT_TRUE(contains(msg, "heightmap.origin_m")) << msg;
  EXPECT_TRUE(contains(msg, "2")) << msg;
  EXPECT_TRUE(contains(msg, "3")) << msg;
  EXPECT_EQ(m.numbers("origin_m", 3).size(), 3u);
  EXPECT_EQ(m.numbers("origin_m").size(), 3u);
  const std::string msg2 = errorOf([&] { m.numbers("scalar"); });
  EXPECT_TRUE(contains(msg2, "heightmap.scalar")) << msg2;
}

TEST(YamlMap, BooleanRejectsGarbage) {
  YamlMap m(YAML::Load("tvg: maybe\n"), "f.yaml: imaging");
  const std::string msg = errorOf([&] { m.boolean("tvg", true); });
  EXPECT_TRUE(contains(msg, "imaging.tvg")) << msg;
  EXPECT_TRUE(contains(msg, "maybe")) << msg;
}

TEST(YamlMap, RequiresAMapping) {
  const std::string msg = errorOf([] { YamlMap m(YAML::Load("[1, 2]"), "f.yaml: water"); });
  EXPECT_TRUE(contains(msg, "f.yaml: water")) << msg;
}

TEST(YamlNumber, NamesWhere) {
  const std::string msg = errorOf([] { yamlNumber(YAML::Load("abc"), "f.yaml: pose[2]"); });
  EXPECT_TRUE(contains(msg, "f.yaml: pose[2]")) << msg;
  EXPECT_DOUBLE_EQ(yamlNumber(YAML::Load("-2.5e1"), "w"), -25.0);
}

TEST(LoadYamlFile, MalformedYamlGivesPathAndLine) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("flsim_yaml_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bad.yaml").string();
  {
    std::ofstream f(path);
    f << "a: 1\nb: [1, 2\nc: {x: 1\n";
  }
  const std::string msg = errorOf([&] { loadYamlFile(path); });
  EXPECT_TRUE(contains(msg, path)) << msg;
  EXPECT_TRUE(contains(msg, "line")) << msg;
  std::filesystem::remove_all(dir);
}

TEST(LoadYamlFile, FolderGivesPath) {
  const std::string path = ::testing::TempDir();
  const std::string msg = errorOf([&] { loadYamlFile(path); });
  EXPECT_TRUE(contains(msg, path)) << msg;
  EXPECT_TRUE(contains(msg, "is a folder")) << msg;
}

// YAML forbids a key twice in a mapping; yaml-cpp keeps both and a lookup finds the first, so
// the second would be silently ignored.
TEST(YamlMap, KeyGivenTwiceNamesIt) {
  const std::string msg = errorOf([] { YamlMap m(YAML::Load("a: 1\nb: 2\na: 3\n"), "f.yaml: sonar"); });
  EXPECT_EQ(msg, "f.yaml: sonar.a: key given twice");
  EXPECT_EQ(errorOf([] { requireUniqueKeys(YAML::Load("{x: 1, x: 1}"), "f.yaml:"); }), "f.yaml: x: key given twice");
  EXPECT_NO_THROW(requireUniqueKeys(YAML::Load("{x: 1, y: {x: 1}}"), "f.yaml:"));
}

TEST(LoadYamlFile, MissingFileGivesPath) {
  const std::string path = "/nonexistent/flsim/no_such_file.yaml";
  const std::string msg = errorOf([&] { loadYamlFile(path); });
  EXPECT_TRUE(contains(msg, path)) << msg;
}

}  // namespace
}  // namespace flsim

namespace flsim {
namespace {

TEST(YamlMapChoice, IndexDefaultAndError) {
  YamlMap m(YAML::Load("mode: frame\nother: 1\n"), "f.yaml:");
  EXPECT_EQ(m.choice("mode", {"scatterer", "frame"}), 1u);
  EXPECT_EQ(m.choice("missing", {"a", "b"}), 0u);
  try {
    YamlMap bad(YAML::Load("mode: sometimes\n"), "f.yaml:");
    bad.choice("mode", {"off", "exponential", "rayleigh"});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "f.yaml: mode: must be off, exponential or rayleigh, got \"sometimes\"");
  }
}

}  // namespace
}  // namespace flsim
