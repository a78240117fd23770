#include "flsim/dataset/dataset_generator.h"

#include <fcntl.h>
#include <sys/file.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "flsim/dataset/png_encoder.h"
#include "flsim/dataset/preview.h"
#include "flsim/labels/place_region.h"
#include "flsim/sonar/frame_io.h"
#include "flsim/util/error.h"
#include "flsim/util/hash.h"
#include "flsim/util/image_io.h"
#include "flsim/util/json_reason.h"
#include "flsim/util/staged_output.h"

#ifndef FLSIM_VERSION
#define FLSIM_VERSION "unknown"
#endif

namespace fs = std::filesystem;
using nlohmann::json;

namespace flsim {

ShardSpec parseShard(const std::string& text, const std::string& flag) {
  const auto slash = text.find('/');
  auto whole = [&](const std::string& s, long& v) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return false;
    v = std::stol(s);
    return true;
  };
  long i = 0, n = 0;
  if (slash == std::string::npos || !whole(text.substr(0, slash), i) || !whole(text.substr(slash + 1), n))
    throw Error(flag + ": expected i/N (e.g. 0/4), got '" + text + "'");
  if (n < 1 || i >= n) throw Error(flag + ": need 0 <= i < N and N >= 1, got '" + text + "'");
  return ShardSpec{int(i), int(n)};
}

namespace {

constexpr const char* kStateDir = ".flsim-dataset";
constexpr const char* kFormat = "flsim-dataset/1";
const char* kSplitNames[kNumSplits] = {"train", "val", "test"};

double round3(double x) {
  return std::round(x * 1000.0) / 1000.0;
}

json pointsJson(const std::array<Vector2, 4>& c) {
  json a = json::array();
  for (const auto& p : c) a.push_back({round3(p.x()), round3(p.y())});
  return a;
}

json obbRoundedJson(const Obb& o) {
  return {{"center", {round3(o.center.x()), round3(o.center.y())}},
          {"angle", std::round(o.angle * 1e6) / 1e6},
          {"size", {round3(o.size.x()), round3(o.size.y())}},
          {"corners", pointsJson(o.corners)}};
}

json boxJson(const ClippedBox& b, const Obb& original) {
  return {{"kept", b.kept},
          {"fraction", std::round(b.visible_fraction * 1e6) / 1e6},
          {"corners_px", pointsJson(b.kept ? b.corners_px : original.corners)}};
}

bool readFileIfExists(const fs::path& p, std::string& out) {
  std::ifstream f(p, std::ios::binary);
  if (!f) return false;
  std::stringstream ss;
  ss << f.rdbuf();
  out = ss.str();
  return true;
}

void makeDirs(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec && !fs::is_directory(p)) throw Error(p.string() + ": cannot create directory: " + ec.message());
}

// `dst` gets the bytes of `src` (already written): a hard link when the filesystem allows it, a
// copy otherwise; through a temporary name so `dst` is never torn.
void linkOrCopy(const fs::path& src, const fs::path& dst, const std::string* bytes) {
  const fs::path tmp = dst.string() + ".tmp-" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove(tmp, ec);
  fs::create_hard_link(src, tmp, ec);
  if (ec) {
    if (bytes) {
      writeFileAtomic(dst, *bytes);
      return;
    }
    fs::copy_file(src, tmp, fs::copy_options::overwrite_existing, ec);
    if (ec) throw Error(dst.string() + ": cannot copy from " + src.string() + ": " + ec.message());
  }
  fs::rename(tmp, dst, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(dst.string() + ": cannot rename temporary file: " + ec.message());
  }
}

bool isStaleTemporary(const fs::path& p) {
  const std::string name = p.filename().string();
  const auto at = name.rfind(".tmp-");
  return at != std::string::npos && at + 5 < name.size() &&
         name.find_first_not_of("0123456789", at + 5) == std::string::npos;
}

// Exclusive lock on the dataset directory for the lifetime of a run.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) : path_(dir / kStateDir / "lock") {
    fd_ = ::open(path_.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0) throw Error(path_.string() + ": cannot open lock file: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw Error(dir.string() + ": another flsim process is writing this dataset");
    }
  }
  ~DirectoryLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  /// Removes the lock file (at the end of a run that got to the end).
  void release() {
    std::error_code ec;
    fs::remove(path_, ec);
    ::close(fd_);
    fd_ = -1;
  }

 private:
  fs::path path_;
  int fd_{-1};
};

std::string yamlQuote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

// ---------------------------------------------------------------------------------------------
// Assembly: everything but the images is a pure function of (plan, fragments, output path).

struct Assembly {
  json manifest;
  bool complete{false};
  long finished{0}, planned{0};
};

std::vector<std::string> stringList(const json& a) {
  std::vector<std::string> v;
  for (const auto& x : a) v.push_back(x.get<std::string>());
  return v;
}

// The shard a run.json names ("?" if it names none).
std::string shardOf(const std::string& run_bytes) {
  try {
    const json j = json::parse(run_bytes);
    if (j.is_object() && j.contains("shard") && j.at("shard").is_string()) return j.at("shard").get<std::string>();
  } catch (const json::exception&) {
  }
  return "?";
}

Assembly assemble(const json& plan, const fs::path& io_root, const fs::path& final_root, ShardSpec shard) {
  Assembly out;
  const json& poses = plan.at("poses");
  const auto detect = stringList(plan.at("classes").at("detect"));
  const auto region = stringList(plan.at("classes").at("region"));
  const json& cfg = plan.at("config");
  const ObbSource source = parseObbSource(cfg.at("labels").at("obb_source").get<std::string>(), "plan.json");
  const int previews = cfg.at("output").at("previews").get<int>();
  const uint64_t seed = cfg.at("seed").get<uint64_t>();
  const double max_range = plan.at("sonar_config").at("max_range_m").get<double>();

  // Counters.
  std::array<long, kNumSplits> images{}, none_images{};
  std::array<std::vector<long>, kNumSplits> objects, regions;
  for (int s = 0; s < kNumSplits; ++s)
    objects[size_t(s)].assign(detect.size(), 0), regions[size_t(s)].assign(region.size(), 0);
  std::map<std::string, long> dropped;
  std::vector<double> ious;
  std::string metadata;
  struct PreviewCandidate {
    uint64_t key;
    size_t line;
    bool has_objects;
  };
  std::vector<PreviewCandidate> candidates;
  std::vector<json> lines;

  for (size_t k = 0; k < poses.size(); ++k) {
    if (int(k % size_t(shard.count)) != shard.index) continue;
    ++out.planned;
    const std::string name = poses[k].at(0).get<std::string>();
    std::string bytes;
    const fs::path part = io_root / kStateDir / "parts" / (name + ".json");
    if (!readFileIfExists(part, bytes)) continue;
    ++out.finished;
    try {
      json meta = json::parse(bytes);
      if (meta.contains("dropped")) {
        ++dropped[meta.at("dropped").get<std::string>()];
        continue;
      }
      const std::string split = meta.at("split").get<std::string>();
      const size_t s = size_t(std::find(kSplitNames, kSplitNames + kNumSplits, split) - kSplitNames);
      if (s >= size_t(kNumSplits)) throw Error(part.string() + ": corrupt fragment: split \"" + split + "\"");
      ++images[s];
      const int rc = meta.at("region_class").get<int>();
      if (rc >= 0 && size_t(rc) < region.size()) ++regions[s][size_t(rc)];
      const int nobj = meta.at("objects").get<int>();
      if (nobj == 0 && rc == kNoneClass) ++none_images[s];
      for (const auto& a : meta.at("assets")) {
        if (a.at("status").get<std::string>() == "written") {
          const size_t c = a.at("class_id").get<size_t>();
          if (c >= detect.size()) throw Error(part.string() + ": corrupt fragment: class " + std::to_string(c));
          ++objects[s][c];
        }
        if (!a.at("iou_pose_pixels").is_null()) ious.push_back(a.at("iou_pose_pixels").get<double>());
      }
      metadata += bytes;
      candidates.push_back({hashKeys(seed, fnv1a64(name), 0x70726576ULL), lines.size(), nobj > 0});
      lines.push_back(std::move(meta));
    } catch (const json::exception& e) {
      throw Error(part.string() + ": corrupt fragment: " + jsonReason(e));
    }
  }
  out.complete = out.finished == out.planned;

  // Per-split summaries.
  json counts = json::object(), obj_counts = json::object(), region_counts = json::object(),
       none_counts = json::object();
  json missing = json::object();
  long total = 0;
  for (int s = 0; s < kNumSplits; ++s) {
    const std::string sn = kSplitNames[s];
    counts[sn] = images[size_t(s)];
    total += images[size_t(s)];
    none_counts[sn] = none_images[size_t(s)];
    json o = json::object(), r = json::object();
    for (size_t c = 0; c < detect.size(); ++c) o[detect[c]] = objects[size_t(s)][c];
    json absent = json::array();
    for (size_t c = 0; c < region.size(); ++c) {
      r[region[c]] = regions[size_t(s)][c];
      if (regions[size_t(s)][c] == 0) absent.push_back(region[c]);
    }
    obj_counts[sn] = o;
    region_counts[sn] = r;
    if (images[size_t(s)] > 0 && !absent.empty()) missing[sn] = absent;
  }
  counts["total"] = total;
  json iou = {{"objects", long(ious.size())}, {"mean", nullptr}, {"median", nullptr}};
  if (!ious.empty()) {
    double sum = 0.0;
    for (double x : ious) sum += x;
    std::vector<double> sorted = ious;
    std::sort(sorted.begin(), sorted.end());
    iou["mean"] = std::round(sum / double(ious.size()) * 1e6) / 1e6;
    iou["median"] = std::round(sorted[sorted.size() / 2] * 1e6) / 1e6;
  }

  // data.yaml, class tables, metadata.
  const fs::path detect_dir = fs::absolute(final_root).lexically_normal() / "detect";
  std::string yaml = "# Ultralytics YOLO OBB dataset written by flsim " FLSIM_VERSION
                     " (task: obb). Labels: class x1 y1 x2 y2 x3 y3 x4 y4, corners normalised to [0, 1].\n";
  yaml += "path: " + yamlQuote(detect_dir.string()) + "\ntrain: images/train\nval: images/val\ntest: images/test\n";
  yaml += "nc: " + std::to_string(detect.size()) + "\nnames:\n";
  for (size_t c = 0; c < detect.size(); ++c) yaml += "  " + std::to_string(c) + ": " + yamlQuote(detect[c]) + "\n";
  writeFileAtomic(io_root / "detect" / "data.yaml", yaml);
  std::string classes;
  for (size_t c = 0; c < region.size(); ++c) classes += std::to_string(c) + " " + region[c] + "\n";
  writeFileAtomic(io_root / "classify" / "classes.txt", classes);
  writeFileAtomic(io_root / "metadata.jsonl", metadata);

  // Previews: a fixed choice (by a hash of the pose) among the finished images, about one in six
  // of them `none`, drawn from the written files and metadata alone.
  long previews_written = 0;
  if (previews > 0 && out.complete && shard.count == 1) {
    std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
    const size_t want = size_t(previews);
    const size_t want_none = want / 6;
    std::vector<size_t> chosen;
    for (const auto& c : candidates)
      if (!c.has_objects && chosen.size() < want_none) chosen.push_back(c.line);
    for (const auto& c : candidates)
      if (c.has_objects && chosen.size() < want) chosen.push_back(c.line);
    for (const auto& c : candidates)
      if (!c.has_objects && chosen.size() < want && std::find(chosen.begin(), chosen.end(), c.line) == chosen.end())
        chosen.push_back(c.line);
    makeDirs(io_root / "previews");
    for (size_t line : chosen) {
      const json& meta = lines[line];
      const cv::Mat fan = readImage(io_root / meta.at("file").get<std::string>());
      const cv::Mat img = drawLabelPreview(fan, meta, source, 2, max_range);
      writePng(io_root / "previews" / (meta.at("name").get<std::string>() + ".png"), img);
      ++previews_written;
    }
  }

  json& m = out.manifest;
  for (const char* key :
       {"format", "flsim_version", "config", "sonar_config", "sonar_config_hash", "image", "scene", "classes"})
    m[key] = plan.at(key);
  m["planning"] = plan.at("planning");
  m["counts"] = {{"images", counts},
                 {"none_images", none_counts},
                 {"objects", obj_counts},
                 {"region_classes", region_counts},
                 {"dropped_views", dropped.empty() ? json::object() : json(dropped)},
                 {"previews", previews_written}};
  m["classify_missing_classes"] = missing;
  m["obb_iou_pose_vs_pixels"] = iou;
  m["files"] = {{"detect", "detect/data.yaml"},
                {"classify", "classify"},
                {"classify_classes", "classify/classes.txt"},
                {"metadata", "metadata.jsonl"},
                {"dota", cfg.at("output").at("dota").get<bool>() ? json("dota") : json(nullptr)}};
  json state = {{"complete", out.complete}, {"planned", out.planned}, {"finished", out.finished}};
  if (shard.count > 1) state["shard"] = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  m["state"] = state;
  writeFileAtomic(io_root / "manifest.json", m.dump(2) + "\n");
  return out;
}

// Every classify split holds a folder for every region class, empty or not: Ultralytics numbers
// a split's classes by the folders in it, so a class missing from val would shift the ids of the
// classes after it there, and validation would score against the wrong classes, silently.
void createLayout(const fs::path& root, bool dota, const std::vector<std::string>& region_classes) {
  for (const char* s : kSplitNames) {
    makeDirs(root / "detect" / "images" / s);
    makeDirs(root / "detect" / "labels" / s);
    for (const std::string& name : region_classes) makeDirs(root / "classify" / s / name);
    if (dota) makeDirs(root / "dota" / s / "labelTxt");
  }
  makeDirs(root / kStateDir / "parts");
}

std::string runJson(ShardSpec shard) {
  return json{{"shard", std::to_string(shard.index) + "/" + std::to_string(shard.count)}}.dump() + "\n";
}

}  // namespace

// ---------------------------------------------------------------------------------------------

struct DatasetGenerator::Worker {
  SonarFrame frame;
};

struct DatasetGenerator::Pool {
  std::mutex mutex;
  std::vector<std::unique_ptr<Worker>> free;
};

DatasetGenerator::DatasetGenerator(const Scene& scene, const SonarConfig& sonar, DatasetConfig config)
    : scene_(scene),
      sonar_(sonar),
      config_(std::move(config)),
      rays_(nullptr),
      renderer_(nullptr),
      labeler_(scene, sonar_, config_.labels),
      pool_(std::make_unique<Pool>()) {
  sonar_.validate();
  config_.validateAgainst(scene, sonar_, config_.source.empty() ? "dataset" : config_.source);
  rays_ = std::make_unique<RayScene>(scene);
  double mean_alt = 0.0;
  for (double a : config_.grid.altitudes_m) mean_alt += a / double(config_.grid.altitudes_m.size());
  renderer_ = std::make_unique<SonarRenderer>(*rays_, sonar_, scene.description.water, -(scene.seabedZ() + mean_alt));
  plan_ = planPoses(scene, *rays_, sonar_, config_);
  require(!plan_.poses.empty(), (config_.source.empty() ? std::string("dataset") : config_.source) +
                                    ": grid: no pose to render (grid.spacing_m " +
                                    formatNumber(config_.grid.spacing_m) +
                                    " leaves no grid point in reach of an asset, or every one was discarded)");

  const json sonar_json = sonarConfigJson(sonar_);
  sonar_hash_ = hex64(fnv1a64(sonar_json.dump()));
  json assets = json::array();
  for (const auto& a : scene.assets)
    assets.push_back(
        {{"name", a.spec.name},
         {"class", a.spec.class_name},
         {"pose",
          {{"x", a.spec.pose.x}, {"y", a.spec.pose.y}, {"z", a.spec.pose.z}, {"yaw_deg", radToDeg(a.spec.pose.yaw)}}},
         {"footprint_m", {a.footprint_m.x(), a.footprint_m.y()}}});
  auto reasons = [](const std::array<long, kNumDiscardReasons>& c) {
    json j = json::object();
    for (int r = 0; r < kNumDiscardReasons; ++r) j[discardReasonName(DiscardReason(r))] = c[size_t(r)];
    return j;
  };
  auto per_split = [](const std::array<long, kNumSplits>& c) {
    return json{{"train", c[0]}, {"val", c[1]}, {"test", c[2]}};
  };
  json poses = json::array();
  for (const auto& p : plan_.poses) poses.push_back({p.name, splitName(p.split)});
  const json plan = {{"format", kFormat},
                     {"flsim_version", FLSIM_VERSION},
                     {"config", config_.toJson(sonar_)},
                     {"sonar_config", sonar_json},
                     {"sonar_config_hash", sonar_hash_},
                     {"image", {{"width_px", sonar_.image_width_px}, {"height_px", sonar_.image_height_px}}},
                     {"scene", {{"path", scene.description.source}, {"assets", assets}}},
                     {"classes", {{"detect", labeler_.detectClasses()}, {"region", labeler_.regionClasses()}}},
                     {"planning",
                      {{"grid_points", plan_.grid_points},
                       {"object_poses", per_split(plan_.object_poses)},
                       {"none_poses_requested", per_split(plan_.none_requested)},
                       {"none_poses", per_split(plan_.none_planned)},
                       {"none_candidates", plan_.none_candidates},
                       {"none_candidates_seeing_an_asset", plan_.none_rejected_visible},
                       {"discarded_object_poses", reasons(plan_.discarded_object)},
                       {"discarded_none_poses", reasons(plan_.discarded_none)},
                       {"images_planned", long(plan_.poses.size())}}},
                     {"poses", poses}};
  plan_bytes_ = plan.dump(1) + "\n";
}

DatasetGenerator::~DatasetGenerator() = default;

std::unique_ptr<DatasetGenerator::Worker> DatasetGenerator::acquire() const {
  std::lock_guard<std::mutex> lock(pool_->mutex);
  if (pool_->free.empty()) return std::make_unique<Worker>();
  auto w = std::move(pool_->free.back());
  pool_->free.pop_back();
  return w;
}

void DatasetGenerator::release(std::unique_ptr<Worker> w) const {
  std::lock_guard<std::mutex> lock(pool_->mutex);
  pool_->free.push_back(std::move(w));
}

long DatasetGenerator::renderOnly(long count) const {
  const long n = std::min<long>(count, long(plan_.poses.size()));
  const Isometry3 X_BS = sonar_.mountPose();
  std::atomic<long> pixels{0};
  tbb::parallel_for(tbb::blocked_range<long>(0, n, 1), [&](const tbb::blocked_range<long>& r) {
    for (long k = r.begin(); k != r.end(); ++k) {
      const DatasetPose& p = plan_.poses[size_t(k)];
      auto w = acquire();
      tbb::this_task_arena::isolate(
          [&] { renderer_->render(p.vehicle.toIsometry() * X_BS, renderSeed(config_.seed, p.id), 0, w->frame); });
      long sum = 0;
      for (uint16_t id : w->frame.fan_instance) sum += id >= 2;
      pixels += sum;
      release(std::move(w));
    }
  });
  return pixels.load();
}

RunSummary DatasetGenerator::run(const fs::path& out_arg, const RunOptions& opt) const {
  if (out_arg.empty()) throw Error("--out: empty path");
  const fs::path out = fs::absolute(out_arg).lexically_normal();
  const ShardSpec shard = opt.shard;
  require(shard.count >= 1 && shard.index >= 0 && shard.index < shard.count, "--shard: need 0 <= i < N");
  std::error_code ec;
  const fs::path state = out / kStateDir;

  if (!opt.resume) {
    if (fs::exists(out, ec)) {
      if (!fs::is_directory(out, ec)) throw Error(out.string() + ": output path exists and is not a directory");
      if (!fs::is_empty(out, ec))
        throw Error(out.string() + ": output directory is not empty (use --resume to continue an interrupted run)");
    }
    fs::create_directories(state, ec);
    if (ec || ::access(state.c_str(), W_OK) != 0)
      throw Error(out.string() + ": cannot create output directory: " + (ec ? ec.message() : std::strerror(errno)));
    writeFileAtomic(state / "plan.json", plan_bytes_);
    writeFileAtomic(state / "run.json", runJson(shard));
  } else {
    std::string existing;
    if (!readFileIfExists(state / "plan.json", existing))
      throw Error(out.string() + ": no interrupted flsim dataset here (" + kStateDir +
                  "/plan.json missing); run without --resume");
    if (existing != plan_bytes_)
      throw Error(out.string() + ": the config, seed, scene or flsim version differ from the run being resumed");
    std::string run_bytes;
    if (!readFileIfExists(state / "run.json", run_bytes)) {  // killed between plan.json and run.json
      run_bytes = runJson(shard);
      writeFileAtomic(state / "run.json", run_bytes);
    }
    if (run_bytes != runJson(shard))
      throw Error(out.string() + ": was written as shard " + shardOf(run_bytes) + ", resume it with the same --shard");
  }
  DirectoryLock lock(out);
  if (opt.resume)  // a killed run can leave temporaries; finished files are never torn
    for (auto it = fs::recursive_directory_iterator(out, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
      if (it->is_regular_file() && isStaleTemporary(it->path())) fs::remove(it->path(), ec);
  createLayout(out, config_.output.dota, labeler_.regionClasses());

  RunSummary summary;
  std::vector<size_t> pending;
  for (size_t k = 0; k < plan_.poses.size(); ++k) {
    if (int(k % size_t(shard.count)) != shard.index) continue;
    ++summary.planned;
    if (fs::exists(state / "parts" / (plan_.poses[k].name + ".json"), ec))
      ++summary.skipped;
    else
      pending.push_back(k);
  }
  const bool stopping = opt.stop_after >= 0 && size_t(opt.stop_after) < pending.size();
  if (stopping) pending.resize(size_t(opt.stop_after));
  if (opt.on_start) opt.on_start(long(pending.size()));

  const Isometry3 X_BS = sonar_.mountPose();
  const std::vector<std::string>& region_names = labeler_.regionClasses();
  const std::vector<std::string>& detect_names = labeler_.detectClasses();
  std::atomic<long> done{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, pending.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t q = r.begin(); q != r.end(); ++q) {
      const DatasetPose& p = plan_.poses[pending[q]];
      auto w = acquire();
      const Isometry3 X_MB = p.vehicle.toIsometry();
      const Isometry3 X_MS = X_MB * X_BS;
      const uint64_t seed = renderSeed(config_.seed, p.id);
      // Isolated: while this thread waits inside the renderer's own parallel loop it must not
      // start another pose (that would nest frames on its stack and grow the worker pool).
      tbb::this_task_arena::isolate([&] { renderer_->render(X_MS, seed, 0, w->frame); });
      const ImageLabels labels = labeler_.label(w->frame, X_MS);
      const std::string split = splitName(p.split);
      const fs::path part = state / "parts" / (p.name + ".json");
      json meta;
      if (p.kind == PoseKind::kObject && !labels.any_visible && !config_.labels.keep_empty_views) {
        meta = {{"name", p.name}, {"split", split}, {"dropped", "no_visible_asset"}};
      } else if (labels.unlabelledVisible()) {  // its echo would train as background
        meta = {{"name", p.name}, {"split", split}, {"dropped", "visible_asset_unlabelled"}};
      } else {
        const SonarFrame& f = w->frame;
        const std::string png = encodeGrayPng(f.fan.data(), f.width, f.height, f.width, config_.output.png);
        const std::string image_rel = "detect/images/" + split + "/" + p.name + ".png";
        const std::string label_rel = "detect/labels/" + split + "/" + p.name + ".txt";
        const std::string& region_name = region_names[size_t(labels.region_class)];
        const std::string classify_rel = "classify/" + split + "/" + region_name + "/" + p.name + ".png";
        writeFileAtomic(out / image_rel, png);
        writeFileAtomic(out / label_rel, labeler_.yoloText(labels));
        std::string dota_rel;
        if (config_.output.dota) {
          dota_rel = "dota/" + split + "/labelTxt/" + p.name + ".txt";
          writeFileAtomic(out / dota_rel, labeler_.dotaText(labels));
        }
        linkOrCopy(out / image_rel, out / classify_rel, &png);

        json assets = json::array();
        for (const AssetLabel& l : labels.assets) {
          const AssetModel& a = scene_.assets[size_t(l.asset)];
          const bool near = l.obb_pose.in_view || l.pixels > 0;
          assets.push_back({{"name", a.spec.name},
                            {"class", detect_names[size_t(l.class_id)]},
                            {"class_id", l.class_id},
                            {"pixels", l.pixels},
                            {"visible", l.visible},
                            {"in_view", l.obb_pose.in_view},
                            {"status", l.visible ? labelStatusName(l.status) : "few_pixels"},
                            {"obb_pose", near ? obbRoundedJson(l.obb_pose) : json(nullptr)},
                            {"obb_pixels", l.obb_pixels ? obbRoundedJson(*l.obb_pixels) : json(nullptr)},
                            {"box_pose", near ? boxJson(l.pose_box, l.obb_pose) : json(nullptr)},
                            {"box_pixels", l.pixel_box ? boxJson(*l.pixel_box, *l.obb_pixels) : json(nullptr)},
                            {"iou_pose_pixels", l.iou ? json(std::round(*l.iou * 1e6) / 1e6) : json(nullptr)}});
        }
        json pose_info = {{"kind", p.kind == PoseKind::kObject ? "object" : "none"},
                          {"altitude_m", p.altitude_m},
                          {"altitude_index", p.altitude_index}};
        if (p.kind == PoseKind::kObject) {
          pose_info["asset"] = scene_.assets[size_t(p.asset)].spec.name;
          pose_info["grid_index"] = p.grid_index;
          pose_info["grid_ij"] = {p.grid_i, p.grid_j};
          pose_info["view_index"] = p.view_index;
          pose_info["view_offset_deg"] = radToDeg(config_.grid.view_offsets_rad[size_t(p.view_index)]);
        } else {
          pose_info["candidate"] = p.grid_index;
        }
        meta = {{"file", image_rel},
                {"label_file", label_rel},
                {"classify_file", classify_rel},
                {"dota_file", dota_rel.empty() ? json(nullptr) : json(dota_rel)},
                {"name", p.name},
                {"split", split},
                {"pose", pose_info},
                {"vehicle_pose", poseJson(X_MB)},
                {"sonar_pose", poseJson(X_MS)},
                {"render_seed", seed},
                {"sonar_config_hash", sonar_hash_},
                {"region_class", labels.region_class},
                {"region_name", region_name},
                {"objects", labels.objects},
                {"obb_source", obbSourceName(config_.labels.obb_source)},
                {"assets", assets}};
      }
      // Last: the fragment marks the image finished.
      writeFileAtomic(part, meta.dump() + "\n");
      release(std::move(w));
      const long d = ++done;
      if (opt.on_progress) opt.on_progress(d, long(pending.size()));
    }
  });
  summary.rendered = done.load();
  if (stopping) return summary;

  const Assembly a = assemble(json::parse(plan_bytes_), out, out, shard);
  summary.complete = a.complete;
  summary.manifest = a.manifest;
  lock.release();
  return summary;
}

// ---------------------------------------------------------------------------------------------

RunSummary mergeDatasetShards(const fs::path& out_arg, const std::vector<fs::path>& shards) {
  if (shards.empty()) throw Error("dataset merge: no shard directories given");
  if (out_arg.empty()) throw Error("dataset merge: empty output path");
  const fs::path out = fs::absolute(out_arg).lexically_normal();
  std::error_code ec;
  if (fs::exists(out, ec) && (!fs::is_directory(out, ec) || !fs::is_empty(out, ec)))
    throw Error(out.string() + ": merge output must not exist or be empty");

  // The shards must come from one plan and cover every part exactly once.
  std::string plan_bytes;
  std::vector<ShardSpec> specs;
  for (const auto& dir : shards) {
    std::string bytes, run_bytes;
    if (!readFileIfExists(dir / kStateDir / "plan.json", bytes))
      throw Error(dir.string() + ": not a flsim dataset shard (" + kStateDir + "/plan.json missing)");
    if (plan_bytes.empty()) plan_bytes = bytes;
    if (bytes != plan_bytes)
      throw Error(dir.string() + ": comes from a different config or seed than " + shards[0].string());
    if (!readFileIfExists(dir / kStateDir / "run.json", run_bytes))
      throw Error(dir.string() + ": " + kStateDir + "/run.json missing");
    try {
      specs.push_back(parseShard(json::parse(run_bytes).at("shard").get<std::string>(), dir.string()));
    } catch (const json::exception& e) {
      throw Error((dir / kStateDir / "run.json").string() + ": corrupt: " + jsonReason(e));
    }
  }
  const int n = specs[0].count;
  std::vector<int> seen(size_t(n), -1);
  for (size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].count != n)
      throw Error(shards[i].string() + ": is shard " + std::to_string(specs[i].index) + "/" +
                  std::to_string(specs[i].count) + " but " + shards[0].string() + " is one of " + std::to_string(n));
    if (seen[size_t(specs[i].index)] >= 0)
      throw Error(shards[i].string() + ": shard " + std::to_string(specs[i].index) + " given twice (also " +
                  shards[size_t(seen[size_t(specs[i].index)])].string() + ")");
    seen[size_t(specs[i].index)] = int(i);
  }
  for (int i = 0; i < n; ++i)
    if (seen[size_t(i)] < 0)
      throw Error("dataset merge: shard " + std::to_string(i) + "/" + std::to_string(n) + " missing");

  const json plan = json::parse(plan_bytes);
  const json& poses = plan.at("poses");
  const bool dota = plan.at("config").at("output").at("dota").get<bool>();
  StagedOutput staged(out);
  const fs::path root = staged.path(".flsim-dataset").parent_path();
  createLayout(root, dota, stringList(plan.at("classes").at("region")));
  writeFileAtomic(root / kStateDir / "plan.json", plan_bytes);
  writeFileAtomic(root / kStateDir / "run.json", runJson(ShardSpec{}));
  std::set<std::string> made;
  long missing = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    const fs::path& dir = shards[size_t(seen[k % size_t(n)])];
    const std::string name = poses[k].at(0).get<std::string>();
    const fs::path part = dir / kStateDir / "parts" / (name + ".json");
    std::string bytes;
    if (!readFileIfExists(part, bytes)) {
      ++missing;
      continue;
    }
    std::vector<std::string> files;  // the image's files, relative to the dataset's root
    try {
      const json meta = json::parse(bytes);
      if (!meta.contains("dropped"))
        for (const char* key : {"file", "label_file", "dota_file", "classify_file"})
          if (!meta.at(key).is_null()) files.push_back(meta.at(key).get<std::string>());
    } catch (const json::exception& e) {
      throw Error(part.string() + ": corrupt fragment: " + jsonReason(e));
    }
    for (const std::string& rel : files) {
      const fs::path dst = root / rel;
      if (made.insert(dst.parent_path().string()).second) makeDirs(dst.parent_path());
      if (!fs::exists(dir / rel, ec)) throw Error((dir / rel).string() + ": missing (the shard is damaged)");
      linkOrCopy(dir / rel, dst, nullptr);
    }
    writeFileAtomic(root / kStateDir / "parts" / (name + ".json"), bytes);
  }
  if (missing > 0)
    throw Error("dataset merge: " + std::to_string(missing) +
                " images are not finished in the shards; complete them with flsim dataset --resume --shard i/N");
  const Assembly a = assemble(plan, root, out, ShardSpec{});
  staged.commit();
  RunSummary s;
  s.planned = a.planned;
  s.skipped = a.finished;
  s.complete = a.complete;
  s.manifest = a.manifest;
  return s;
}

}  // namespace flsim
