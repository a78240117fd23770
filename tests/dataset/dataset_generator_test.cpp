// Whole datasets on a tiny scene and sonar: the files pass the checks Ultralytics' loaders make,
// and the bytes do not depend on the thread count, on interruptions (resume) or on sharding.
#include "flsim/dataset/dataset_generator.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "dataset_test_util.h"
#include "flsim/util/error.h"
#include "flsim/util/staged_output.h"

namespace flsim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> splitWords(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  std::string s;
  while (in >> s) w.push_back(s);
  return w;
}

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) v.push_back(l);
  return v;
}

class DatasetRun : public ::testing::Test {
 protected:
  RunSummary runInto(const fs::path& out, RunOptions o = {}) const {
    const DatasetGenerator g(scene_, sonar_, cfg_);
    return g.run(out, o);
  }
  Scene scene_ = test::tinyScene();
  SonarConfig sonar_ = test::tinySonar();
  DatasetConfig cfg_ = test::tinyConfig();
};

// The checks of Ultralytics' verify_image_label (OBB) and of its dataset loaders, and the
// promises of the layout.
TEST_F(DatasetRun, FilesPassTheChecksOfUltralyticsLoaders) {
  const fs::path dir = test::testDir(), d = dir / "ds";
  const RunSummary s = runInto(d);
  ASSERT_TRUE(s.complete);
  const DatasetGenerator g(scene_, sonar_, cfg_);
  const auto& region_names = g.labeler().regionClasses();

  // data.yaml: the keys Ultralytics reads, names count == nc, an absolute existing path.
  const YAML::Node data = YAML::LoadFile((d / "detect" / "data.yaml").string());
  for (const char* key : {"path", "train", "val", "test", "names", "nc"}) ASSERT_TRUE(data[key]) << key;
  const int nc = data["nc"].as<int>();
  EXPECT_EQ(nc, 2);
  EXPECT_EQ(int(data["names"].size()), nc);
  EXPECT_EQ(data["names"][0].as<std::string>(), "box");
  EXPECT_EQ(data["names"][1].as<std::string>(), "drum");
  EXPECT_EQ(fs::path(data["path"].as<std::string>()), fs::absolute(d / "detect"));

  long images = 0, empty_labels = 0, objects = 0;
  std::map<std::string, std::string> image_split;
  for (const char* split : {"train", "val", "test"}) {
    const fs::path img_dir = d / "detect" / data[split].as<std::string>();
    const fs::path lbl_dir = d / "detect" / "labels" / split;
    ASSERT_TRUE(fs::is_directory(img_dir)) << img_dir;
    std::set<std::string> stems, label_stems;
    for (const auto& e : fs::directory_iterator(img_dir)) {
      ASSERT_EQ(e.path().extension(), ".png") << e.path();
      stems.insert(e.path().stem().string());
      const cv::Mat im = cv::imread(e.path().string(), cv::IMREAD_UNCHANGED);
      ASSERT_FALSE(im.empty()) << e.path();
      EXPECT_EQ(im.type(), CV_8UC1);
      EXPECT_EQ(im.cols, sonar_.image_width_px);
      EXPECT_EQ(im.rows, sonar_.image_height_px);
      image_split[e.path().stem().string()] = split;
    }
    for (const auto& e : fs::directory_iterator(lbl_dir)) {
      label_stems.insert(e.path().stem().string());
      const auto lines = linesOf(test::readFile(e.path()));
      empty_labels += lines.empty();
      std::set<std::string> unique(lines.begin(), lines.end());
      EXPECT_EQ(unique.size(), lines.size()) << "duplicate rows in " << e.path();
      for (const auto& line : lines) {
        const auto w = splitWords(line);
        ASSERT_EQ(w.size(), 9u) << e.path() << ": " << line;
        const int cls = std::stoi(w[0]);
        EXPECT_GE(cls, 0);
        EXPECT_LT(cls, nc);
        for (size_t i = 1; i < 9; ++i) {
          const double v = std::stod(w[i]);
          EXPECT_GE(v, 0.0) << e.path() << ": " << line;
          EXPECT_LE(v, 1.0) << e.path() << ": " << line;
        }
        ++objects;
      }
    }
    EXPECT_EQ(stems, label_stems) << split;
    images += long(stems.size());
  }
  EXPECT_EQ(images, long(s.manifest["counts"]["images"]["total"].get<long>()));
  EXPECT_GT(objects, 20);
  EXPECT_GT(empty_labels, 0);

  // Classification: every image in exactly one class folder of its split, same bytes; folder
  // names are region class names whose sorted order is the id order.
  std::map<std::string, int> seen;
  for (const char* split : {"train", "val", "test"})
    for (const auto& cls : fs::directory_iterator(d / "classify" / split)) {
      const std::string name = cls.path().filename().string();
      const auto it = std::find(region_names.begin(), region_names.end(), name);
      ASSERT_NE(it, region_names.end()) << name;
      EXPECT_EQ(std::stoi(name.substr(0, 2)), int(it - region_names.begin()));
      for (const auto& f : fs::directory_iterator(cls.path())) {
        const std::string stem = f.path().stem().string();
        ++seen[stem];
        EXPECT_EQ(image_split[stem], split) << stem;
        EXPECT_EQ(test::readFile(f.path()), test::readFile(d / "detect" / "images" / split / (stem + ".png")));
      }
    }
  EXPECT_EQ(long(seen.size()), images);
  for (const auto& [stem, n] : seen) EXPECT_EQ(n, 1) << stem;
  // Every split has a folder for every region class (else Ultralytics' ids shift in the split).
  for (const char* split : {"train", "val", "test"}) {
    std::vector<std::string> folders;
    for (const auto& cls : fs::directory_iterator(d / "classify" / split))
      folders.push_back(cls.path().filename().string());
    std::sort(folders.begin(), folders.end());
    EXPECT_EQ(folders, region_names) << split;
  }
  std::vector<std::string> sorted = region_names;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, region_names);
  EXPECT_EQ(linesOf(test::readFile(d / "classify" / "classes.txt")).size(), region_names.size());

  // metadata.jsonl: one line per image, with poses, OBBs, visibility and the region class; none
  // images have empty label files and sit in the none folder.
  const auto meta = linesOf(test::readFile(d / "metadata.jsonl"));
  ASSERT_EQ(long(meta.size()), images);
  long none = 0;
  for (const auto& line : meta) {
    const json m = json::parse(line);
    for (const char* key :
         {"file", "split", "vehicle_pose", "sonar_pose", "sonar_config_hash", "region_class", "assets"})
      ASSERT_TRUE(m.contains(key)) << key;
    EXPECT_EQ(m["sonar_pose"]["matrix"].size(), 4u);
    EXPECT_EQ(m["assets"].size(), 2u);
    EXPECT_TRUE(fs::exists(d / m["file"].get<std::string>()));
    EXPECT_TRUE(fs::exists(d / m["dota_file"].get<std::string>()));
    if (m["region_class"] == 0 && m["objects"] == 0) {
      ++none;
      EXPECT_EQ(fs::file_size(d / m["label_file"].get<std::string>()), 0u);
      EXPECT_NE(m["classify_file"].get<std::string>().find("/00_none/"), std::string::npos);
    }
    for (const auto& a : m["assets"])
      if (a["visible"].get<bool>()) {
        EXPECT_FALSE(a["obb_pose"].is_null());
        EXPECT_FALSE(a["obb_pixels"].is_null());
        EXPECT_GE(a["pixels"].get<long>(), cfg_.labels.min_visible_pixels);
        // Every visible asset of an image kept has its label line (an image where one would have
        // none, its box mostly outside the fan, is dropped: its echo would train as background).
        EXPECT_EQ(a["status"], "written") << m["name"];
      }
  }
  EXPECT_GT(none, 3);

  // manifest.json: per-split counts add up; discards and the state are recorded.
  const json man = json::parse(test::readFile(d / "manifest.json"));
  EXPECT_TRUE(man["state"]["complete"].get<bool>());
  EXPECT_EQ(man["config"]["seed"], 7);
  EXPECT_TRUE(man.contains("flsim_version"));
  EXPECT_EQ(man["planning"]["discarded_object_poses"].size(), 4u);
  long by_region = 0, by_split = 0, by_class = 0;
  for (const char* split : {"train", "val", "test"}) {
    by_split += man["counts"]["images"][split].get<long>();
    for (const auto& [k, v] : man["counts"]["region_classes"][split].items()) by_region += v.get<long>();
    for (const auto& [k, v] : man["counts"]["objects"][split].items()) by_class += v.get<long>();
  }
  EXPECT_EQ(by_split, images);
  EXPECT_EQ(by_region, images);
  EXPECT_EQ(by_class, objects);
  EXPECT_GT(man["counts"]["objects"]["train"]["box"].get<long>(), 0);
  EXPECT_GT(man["counts"]["objects"]["train"]["drum"].get<long>(), 0);
  EXPECT_GT(man["obb_iou_pose_vs_pixels"]["objects"].get<long>(), 0);

  // Previews: as many as asked, readable, larger than the fan (drawn at 2x).
  long previews = 0;
  for (const auto& e : fs::directory_iterator(d / "previews")) {
    const cv::Mat p = cv::imread(e.path().string());
    EXPECT_GT(p.cols, 2 * sonar_.image_width_px - 1);
    ++previews;
  }
  EXPECT_EQ(previews, 3);
  EXPECT_FALSE(fs::exists(d / ".flsim-dataset" / "lock"));
  fs::remove_all(dir);
}

TEST_F(DatasetRun, SameBytesForAnyThreadCount) {
  const fs::path dir = test::testDir(), d = dir / "ds";
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    runInto(d);
  }
  fs::rename(d, dir / "one_thread");
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    runInto(d);
  }
  test::expectSameTree(dir / "one_thread", d);
  fs::remove_all(dir);
}

TEST_F(DatasetRun, ResumeAfterAnInterruptionGivesTheSameBytes) {
  const fs::path dir = test::testDir(), d = dir / "ds";
  runInto(d);
  fs::rename(d, dir / "reference");

  RunOptions stop;
  stop.stop_after = 9;
  const RunSummary partial = runInto(d, stop);
  EXPECT_FALSE(partial.complete);
  EXPECT_EQ(partial.rendered, 9);
  EXPECT_FALSE(fs::exists(d / "metadata.jsonl"));
  // What a kill can leave: a temporary, and an image whose files were written but whose
  // fragment (the finished mark) was not; its PNG may hold anything.
  const fs::path parts = d / ".flsim-dataset" / "parts";
  std::vector<fs::path> done;
  for (const auto& e : fs::directory_iterator(parts)) done.push_back(e.path());
  ASSERT_EQ(done.size(), 9u);
  std::sort(done.begin(), done.end());
  const json victim = json::parse(test::readFile(done[0]));
  fs::remove(done[0]);
  if (victim.contains("file")) writeFileAtomic(d / victim["file"].get<std::string>(), "not a png");
  writeFileAtomic(d / "detect" / "images" / "train" / "x.png.tmp-424242", "half");

  // A different config must not resume this directory.
  DatasetConfig other = cfg_;
  other.seed = 8;
  RunOptions resume;
  resume.resume = true;
  const auto before = test::treeOf(d);
  try {
    DatasetGenerator(scene_, sonar_, other).run(d, resume);
    FAIL() << "resumed with another seed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("differ"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::treeOf(d), before);

  const RunSummary rest = runInto(d, resume);
  EXPECT_TRUE(rest.complete);
  EXPECT_EQ(rest.skipped, 8);
  EXPECT_EQ(rest.rendered + rest.skipped, rest.planned);
  test::expectSameTree(dir / "reference", d);
  // Resuming a complete dataset renders nothing and changes nothing.
  const RunSummary again = runInto(d, resume);
  EXPECT_EQ(again.rendered, 0);
  test::expectSameTree(dir / "reference", d);
  fs::remove_all(dir);
}

// A damaged fragment (valid JSON of the wrong shape) is named as such, not an internal error.
TEST_F(DatasetRun, DamagedFragmentIsNamedOnResume) {
  for (const char* damage : {"{}", "[]",
                             "{\"split\": \"train\", \"region_class\": 0, \"objects\": 1, "
                             "\"assets\": [{\"status\": \"written\", \"class_id\": 99, "
                             "\"iou_pose_pixels\": null}]}"}) {
    SCOPED_TRACE(damage);
    const fs::path dir = test::testDir(), d = dir / "ds";
    RunOptions stop;
    stop.stop_after = 3;
    runInto(d, stop);
    std::vector<fs::path> done;
    for (const auto& e : fs::directory_iterator(d / ".flsim-dataset" / "parts")) done.push_back(e.path());
    ASSERT_FALSE(done.empty());
    writeFileAtomic(done[0], damage);
    RunOptions resume;
    resume.resume = true;
    try {
      runInto(d, resume);
      ADD_FAILURE() << "resumed over a damaged fragment";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(done[0].string() + ": corrupt fragment"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
  }
}

TEST_F(DatasetRun, ShardsMergeIntoTheBytesOfOneRun) {
  const fs::path dir = test::testDir(), d = dir / "ds";
  runInto(d);
  fs::rename(d, dir / "reference");
  std::vector<fs::path> shards;
  std::set<std::string> names;
  long total = 0;
  for (int i = 0; i < 3; ++i) {
    RunOptions o;
    o.shard = ShardSpec{i, 3};
    shards.push_back(dir / ("shard" + std::to_string(i)));
    const RunSummary s = runInto(shards.back(), o);
    EXPECT_TRUE(s.complete);
    EXPECT_FALSE(fs::exists(shards.back() / "previews"));
    for (const auto& e : fs::directory_iterator(shards.back() / ".flsim-dataset" / "parts")) {
      EXPECT_TRUE(names.insert(e.path().filename().string()).second) << "in two shards: " << e.path();
      ++total;
    }
  }
  const json ref = json::parse(test::readFile(dir / "reference" / "manifest.json"));
  EXPECT_EQ(total, ref["state"]["planned"].get<long>());

  // Bad merges fail before writing anything.
  EXPECT_THROW(mergeDatasetShards(d, {shards[0], shards[1]}), Error);
  EXPECT_THROW(mergeDatasetShards(d, {shards[0], shards[1], shards[1]}), Error);
  EXPECT_FALSE(fs::exists(d));
  RunOptions partial;
  partial.shard = ShardSpec{2, 3};
  partial.stop_after = 2;
  runInto(dir / "partial2", partial);
  try {
    mergeDatasetShards(d, {shards[0], shards[1], dir / "partial2"});
    FAIL() << "merged an unfinished shard";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not finished"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(d));

  const RunSummary merged = mergeDatasetShards(d, {shards[2], shards[0], shards[1]});
  EXPECT_TRUE(merged.complete);
  test::expectSameTree(dir / "reference", d);
  fs::remove_all(dir);
}

TEST_F(DatasetRun, BadInputFailsBeforeWritingAnything) {
  const fs::path dir = test::testDir(), d = dir / "ds";
  DatasetConfig bad = cfg_;
  bad.assets = {"nope"};
  EXPECT_THROW(DatasetGenerator(scene_, sonar_, bad), Error);
  bad = cfg_;
  bad.splits.share = {0.5, 0.2, 0.2};
  EXPECT_THROW(DatasetGenerator(scene_, sonar_, bad), Error);
  SonarConfig bad_sonar = sonar_;
  bad_sonar.max_range_m = -1.0;
  EXPECT_THROW(DatasetGenerator(scene_, bad_sonar, cfg_), Error);
  EXPECT_FALSE(fs::exists(d));
  // A non-empty directory is not overwritten; resume needs an interrupted dataset.
  fs::create_directories(d);
  writeFileAtomic(d / "keep.txt", "mine");
  EXPECT_THROW(runInto(d), Error);
  RunOptions resume;
  resume.resume = true;
  EXPECT_THROW(runInto(d, resume), Error);
  EXPECT_EQ(test::treeOf(d).size(), 1u);
  EXPECT_THROW(runInto("/proc/flsim-no-such-dir/ds"), Error);
  EXPECT_THROW(parseShard("3/3"), Error);
  EXPECT_THROW(parseShard("1"), Error);
  EXPECT_THROW(parseShard("-1/2"), Error);
  EXPECT_EQ(parseShard("2/5").index, 2);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// The tool end to end.

std::string quote(const std::string& s) {
  return "'" + s + "'";
}

struct CliRun {
  int code{-1};
  std::string out, err;
};

CliRun flsim(const std::string& args, const fs::path& dir) {
  const fs::path o = dir / "stdout.txt", e = dir / "stderr.txt";
  const std::string cmd = "cd " + quote(FLSIM_SOURCE_DIR) + " && " + quote(FLSIM_BINARY) + " " + args + " >" +
                          quote(o.string()) + " 2>" + quote(e.string());
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = test::readFile(o);
  r.err = test::readFile(e);
  return r;
}

// Writes a small sonar and a dataset config around the default plant's manifold.
fs::path writeCliConfig(const fs::path& dir) {
  {
    std::ofstream s(dir / "sonar.yaml");
    s << "num_beams: 64\nelevation_rays: 16\nimage: {width_px: 110, height_px: 128}\n";
  }
  std::ofstream c(dir / "dataset.yaml");
  c << "scene: " << (fs::path(FLSIM_SOURCE_DIR) / "scenes" / "plant.yaml").string() << "\n"
    << "sonar: sonar.yaml\nassets: [manifold]\nseed: 3\n"
    << "grid: {spacing_m: 1.25, min_distance_m: 4, max_distance_m: 12, altitudes_m: [3], view_offsets_deg: [0, -15, "
       "15]}\n"
    << "labels: {min_visible_pixels: 5}\nnone: {ratio: 0.05}\n";
  return dir / "dataset.yaml";
}

TEST(DatasetCli, BadConfigGivesOneErrorLineAndNoOutput) {
  const fs::path dir = test::testDir();
  {
    std::ofstream c(dir / "bad.yaml");
    c << "scene: plant.yaml\ngrid: {spacing: 2}\n";
  }
  const CliRun r =
      flsim("dataset --config " + quote((dir / "bad.yaml").string()) + " --out " + quote((dir / "out").string()), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("flsim: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("bad.yaml: grid.spacing: unknown key"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  const CliRun no_config = flsim("dataset --out " + quote((dir / "out").string()), dir);
  EXPECT_NE(no_config.code, 0);
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(DatasetCli, KilledRunResumesAndShardsMergeToTheSameBytes) {
  const fs::path dir = test::testDir();
  const fs::path cfg = writeCliConfig(dir), d = dir / "ds";
  const std::string base = "dataset --config " + quote(cfg.string()) + " --out " + quote(d.string());
  const CliRun ref = flsim("--threads 2 " + base, dir);
  ASSERT_EQ(ref.code, 0) << ref.err;
  EXPECT_NE(ref.out.find("complete"), std::string::npos) << ref.out;
  EXPECT_NE(ref.err.find("flsim dataset: "), std::string::npos) << ref.err;  // plain progress lines
  fs::rename(d, dir / "reference");
  const long planned = json::parse(test::readFile(dir / "reference" / "manifest.json"))["state"]["planned"];
  ASSERT_GT(planned, 300);

  // Kill -9 a single-threaded run once it has finished some images, at whatever moment.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    if (::chdir(FLSIM_SOURCE_DIR) != 0) _exit(126);
    ::execl(FLSIM_BINARY, FLSIM_BINARY, "--threads", "1", "dataset", "--config", cfg.c_str(), "--out", d.c_str(),
            static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path parts = d / ".flsim-dataset" / "parts";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  long finished = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    finished = 0;
    for (auto it = fs::directory_iterator(parts, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
      finished += it->path().extension() == ".json";
    if (finished >= 40) break;
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be killed";
  EXPECT_FALSE(fs::exists(d / "metadata.jsonl"));

  const CliRun resumed = flsim("--threads 2 " + base + " --resume", dir);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  test::expectSameTree(dir / "reference", d);
  fs::remove_all(d);

  // Two shards through the tool, merged: the same bytes again.
  for (int i = 0; i < 2; ++i) {
    const CliRun s =
        flsim("dataset --config " + quote(cfg.string()) + " --out " +
                  quote((dir / ("s" + std::to_string(i))).string()) + " --shard " + std::to_string(i) + "/2",
              dir);
    ASSERT_EQ(s.code, 0) << s.err;
  }
  const CliRun m = flsim("dataset merge --out " + quote(d.string()) + " " + quote((dir / "s1").string()) + " " +
                             quote((dir / "s0").string()),
                         dir);
  ASSERT_EQ(m.code, 0) << m.err;
  test::expectSameTree(dir / "reference", d);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace flsim
