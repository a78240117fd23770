#include "flsim/mission/mission_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "flsim/labels/place_region.h"
#include "flsim/nav/trajectory_io.h"
#include "flsim/sonar/frame_io.h"
#include "flsim/util/image_io.h"

namespace flsim {
namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// The estimate's colour in every plot (Paul Tol's purple: apart from nav's truth blue and dead
// reckoning orange).
const Rgb kEstimateColor{170, 51, 119};

nlohmann::json pose2Json(const Pose2& p) {
  return {{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}};
}

// -1 sentinel -> null in JSON.
nlohmann::json orNull(double v) {
  return v < 0.0 ? nlohmann::json(nullptr) : nlohmann::json(v);
}

}  // namespace

std::string stepsCsv(const MissionResult& r) {
  std::string s =
      "frame,t_s,distance_m,x_true_m,y_true_m,yaw_true_rad,x_est_m,y_est_m,yaw_est_rad,x_dr_m,y_dr_m,yaw_dr_rad,"
      "position_error_m,yaw_error_rad,dr_position_error_m,position_std_m,ess,resampled,particles,injected,modes,"
      "top_mode_weight,detections,true_detections,detections_used,region_class,true_region_class,prec_applied,"
      "rendered\n";
  char line[640];
  for (const StepRecord& t : r.steps) {
    std::snprintf(line, sizeof line,
                  "%zu,%.3f,%.3f,%.4f,%.4f,%.6f,%.4f,%.4f,%.6f,%.4f,%.4f,%.6f,%.4f,%.6f,%.4f,%.4f,%.1f,%d,%zu,%zu,%zu,"
                  "%.4f,%d,%d,%d,%d,%d,%d,%d\n",
                  t.frame, t.t_s, t.distance_m, t.truth.x, t.truth.y, t.truth.yaw, t.estimate.x, t.estimate.y,
                  t.estimate.yaw, t.dead_reckoning.x, t.dead_reckoning.y, wrapAngle(t.dead_reckoning.yaw),
                  t.position_error_m, t.yaw_error_rad, t.dr_position_error_m, t.position_std_m, t.ess, int(t.resampled),
                  t.particles, t.injected, t.clusters, t.top_mode_weight, t.detections, t.true_detections,
                  t.detections_used, t.region_class, t.true_region_class, int(t.prec_applied), int(t.rendered));
    s += line;
  }
  return s;
}

nlohmann::json metricsJson(const MissionSetup& setup, const MissionResult& r) {
  const MissionMetrics& m = r.metrics;
  const MissionOptions& o = r.options;
  const PfParams& p = o.pf;
  nlohmann::json j;
  j["mission"] = r.mission_name;
  j["mission_file"] = setup.mission().source;
  j["scene_file"] = setup.mission().scene_path;
  j["mode"] = runModeName(o.mode);
  j["observations"] = observationSetName(o.observations);
  j["particles"] = r.particles;
  j["init_radius_m"] = r.init_radius_m;
  j["seed"] = o.seed;
  j["frames"] = m.frames;
  j["frames_rendered"] = m.frames_rendered;
  j["duration_s"] = m.duration_s;
  j["distance_m"] = m.distance_m;
  j["final_position_error_m"] = m.final_position_error_m;
  j["final_yaw_error_rad"] = m.final_yaw_error_rad;
  j["mean_position_error_m"] = m.mean_position_error_m;
  j["rmse_position_m"] = m.rmse_position_m;
  j["max_position_error_m"] = m.max_position_error_m;
  j["mean_abs_yaw_error_rad"] = m.mean_abs_yaw_error_rad;
  j["convergence"] = {{"definition",
                       "first frame from which the position error stays below error_m and |yaw error| below "
                       "yaw_rad until the end of the mission"},
                      {"error_m", o.converged_error_m},
                      {"yaw_rad", o.converged_yaw_rad},
                      {"converged", m.converged},
                      {"distance_m", orNull(m.convergence_distance_m)},
                      {"time_s", orNull(m.convergence_time_s)},
                      {"mean_position_error_after_m", orNull(m.mean_position_error_after_convergence_m)},
                      {"mean_abs_yaw_error_after_rad", orNull(m.mean_abs_yaw_error_after_convergence_rad)}};
  j["dead_reckoning"] = {{"final_position_error_m", m.dr_final_position_error_m},
                         {"max_position_error_m", m.dr_max_position_error_m}};
  j["perception"] = {{"detections", m.detections},
                     {"true_detections", m.true_detections},
                     {"false_detections", m.false_detections},
                     {"region_frames", m.region_frames},
                     {"region_correct", m.region_correct}};
  j["timing"] = {{"wall_time_s", m.wall_time_s},
                 {"render_time_s", m.render_time_s},
                 {"perception_time_s", m.perception_time_s},
                 {"filter_time_s", m.filter_time_s},
                 {"estimate_time_s", m.estimate_time_s},
                 {"mean_update_us", m.mean_update_us}};
  j["mission_realtime_factor"] = m.mission_realtime_factor;
  j["final_estimate"] = r.steps.empty() ? nlohmann::json(nullptr) : pose2Json(r.steps.back().estimate);
  j["final_truth"] = r.steps.empty() ? nlohmann::json(nullptr) : pose2Json(r.steps.back().truth);
  j["pf"] = {
      {"motion",
       {{"alpha1", p.motion.alpha1},
        {"alpha2", p.motion.alpha2},
        {"alpha3", p.motion.alpha3},
        {"alpha4", p.motion.alpha4},
        {"min_translation_std_m", p.motion.min_translation_std_m},
        {"min_rotation_std_rad", p.motion.min_rotation_std_rad}}},
      {"sad", {{"eta", p.sad.eta}, {"outlier_distance", p.sad.outlier_distance}}},
      {"prec", {{"alpha", p.prec.alpha}}},
      {"resample",
       {{"ess_threshold", p.resample.ess_threshold},
        {"roughen_xy_m", p.resample.roughen_xy_m},
        {"roughen_yaw_rad", p.resample.roughen_yaw_rad}}},
      {"recovery",
       {{"enabled", p.recovery.enabled},
        {"alpha_slow", p.recovery.alpha_slow},
        {"alpha_fast", p.recovery.alpha_fast},
        {"radius_m", p.recovery.radius_m}}},
      {"orbit", {{"fraction", p.orbit.fraction}}},
      {"sensor_reset",
       {{"enabled", p.sensor_reset.enabled},
        {"likelihood_threshold", p.sensor_reset.likelihood_threshold},
        {"smoothing", p.sensor_reset.smoothing},
        {"max_fraction", p.sensor_reset.max_fraction},
        {"center_std_px", p.sensor_reset.center_std_px},
        {"angle_std_rad", p.sensor_reset.angle_std_rad}}},
      {"kld",
       {{"enabled", p.kld.enabled}, {"min_particles", p.kld.min_particles}, {"max_particles", p.kld.max_particles}}},
      {"estimate",
       {{"cell_xy_m", p.estimate.cell_xy_m},
        {"cell_yaw_rad", p.estimate.cell_yaw_rad},
        {"max_modes", p.estimate.max_modes}}}};
  const SimulatedDetectorParams& d = o.detector;
  j["detector"] = {{"min_pixels", d.min_pixels},
                   {"miss_probability", d.miss_probability},
                   {"center_noise_px", d.center_noise_px},
                   {"angle_noise_rad", d.angle_noise_rad},
                   {"size_noise", d.size_noise},
                   {"class_confusion", d.class_confusion},
                   {"false_positives_per_frame", d.false_positives_per_frame}};
  const SimulatedPlaceParams& q = o.place;
  j["place_recognizer"] = {{"min_pixels", q.min_pixels},
                           {"wrong_region_probability", q.wrong_region_probability},
                           {"none_probability", q.none_probability},
                           {"false_region_probability", q.false_region_probability}};
  j["sonar"] = sonarConfigJson(setup.sonar());
  return j;
}

Plot missionMapPlot(const MissionSetup& setup, const MissionResult& r) {
  const std::string title = r.mission_name + ": " + runModeName(r.options.mode) + ", PF-" +
                            (r.options.observations == ObservationSet::kSad ? "SAD" : "(SAD+PRec)") +
                            (r.options.pf.sensor_reset.enabled ? "+SR" : "") + ", N = " + std::to_string(r.particles) +
                            ", seed " + std::to_string(r.options.seed);
  Plot plot = trajectoryMapPlot(setup.scene(), r.truth, &r.dead_reckoning, title);
  plot.width_px = 1100;
  plot.height_px = 900;
  // Particle clouds first (under the lines), one colour each, labelled by distance travelled.
  static const Rgb kCloud[] = {{230, 159, 0},   {86, 180, 233},  {0, 158, 115},
                               {204, 121, 167}, {120, 120, 120}, {120, 70, 20}};
  std::vector<ScatterSeries> clouds;
  for (size_t i = 0; i < r.snapshots.size(); ++i) {
    const ParticleSnapshot& s = r.snapshots[i];
    ScatterSeries c;
    c.label = "particles at " + fmt("%.0f", s.distance_m) + " m (" + fmt("%.0f", s.t_s) + " s)";
    c.x = s.x;
    c.y = s.y;
    c.color = kCloud[i % 6];
    c.size_px = 1.5;
    c.alpha = 0.45;
    clouds.push_back(std::move(c));
  }
  plot.scatters.insert(plot.scatters.begin(), clouds.begin(), clouds.end());
  LineSeries est = poseLine(r.estimate, "estimate (heaviest mode)", kEstimateColor, 1.5);
  plot.lines.push_back(std::move(est));
  return plot;
}

cv::Mat missionErrorImage(const MissionResult& r) {
  Plot pos;
  pos.title = r.mission_name + ": position error vs distance travelled (" + runModeName(r.options.mode) + ", " +
              observationSetName(r.options.observations) + ")";
  pos.x_label = "distance travelled [m]";
  pos.y_label = "position error [m]";
  pos.width_px = 1100;
  pos.height_px = 450;
  LineSeries e, dr, sd;
  e.label = "estimate";
  e.color = kEstimateColor;
  dr.label = "dead reckoning";
  dr.color = paletteColor(1);
  dr.dashed = true;
  sd.label = "estimate std (heaviest mode)";
  sd.color = Rgb{150, 150, 150};
  sd.width_px = 1.0;
  for (const StepRecord& s : r.steps) {
    e.x.push_back(s.distance_m), e.y.push_back(s.position_error_m);
    dr.x.push_back(s.distance_m), dr.y.push_back(s.dr_position_error_m);
    sd.x.push_back(s.distance_m), sd.y.push_back(s.position_std_m);
  }
  pos.lines = {sd, dr, e};
  double ymax = 0.5;
  for (double v : e.y) ymax = std::max(ymax, v);
  for (double v : dr.y) ymax = std::max(ymax, v);
  pos.y_range = std::make_pair(0.0, ymax * 1.05);
  if (!r.steps.empty()) pos.x_range = std::make_pair(0.0, std::max(1.0, r.steps.back().distance_m));

  Plot yaw;
  yaw.title = "yaw error vs distance travelled";
  yaw.x_label = "distance travelled [m]";
  yaw.y_label = "yaw error [deg]";
  yaw.width_px = 1100;
  yaw.height_px = 400;
  LineSeries y;
  y.label = "estimate - truth";
  y.color = kEstimateColor;
  double ya = 1.0;
  for (const StepRecord& s : r.steps) {
    y.x.push_back(s.distance_m), y.y.push_back(radToDeg(s.yaw_error_rad));
    ya = std::max(ya, std::abs(radToDeg(s.yaw_error_rad)));
  }
  yaw.lines = {y};
  yaw.y_range = std::make_pair(-ya * 1.05, ya * 1.05);
  yaw.x_range = pos.x_range;
  cv::Mat out;
  cv::vconcat(renderPlot(pos), renderPlot(yaw), out);
  return out;
}

cv::Mat frameOverlay(const MissionSetup& setup, const FrameView& v) {
  cv::Mat grey = fanImage(v.frame), img;
  cv::cvtColor(grey, img, cv::COLOR_GRAY2BGR);
  auto poly = [&](const Obb& o, const cv::Scalar& color, int width) {
    std::vector<cv::Point> pts;
    for (const Vector2& c : o.corners) pts.emplace_back(int(std::lround(c.x() * 16)), int(std::lround(c.y() * 16)));
    cv::polylines(img, pts, true, color, width, cv::LINE_AA, 4);
  };
  // What the estimate predicts (orange), under the detections.
  const Isometry3 X_MS_est =
      v.estimate.pose.toIsometry(v.X_MS_true.translation().z() - setup.sonar().mountPose().translation().z()) *
      setup.sonar().mountPose();
  const ProjectionModel pm(setup.sonar());
  for (const MapAsset& a : setup.mapAssets()) {
    const Obb o = projectObb(X_MS_est, a.X_MA, a.footprint_m, pm);
    if (o.in_view) poly(o, cv::Scalar(0, 140, 255), 1);
  }
  const std::vector<std::string>& names = setup.detectorClasses();
  for (const Detection& d : v.detections) {
    const bool real = d.source_asset >= 0;
    const cv::Scalar color = real ? cv::Scalar(80, 220, 60) : cv::Scalar(220, 60, 220);
    poly(d.toObb(), color, 2);
    const std::string name = d.class_id >= 0 && size_t(d.class_id) < names.size() ? names[size_t(d.class_id)] : "?";
    cv::putText(img, name + fmt(" %.2f", d.score), cv::Point(int(d.center_px.x()) + 6, int(d.center_px.y()) - 6),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, color, 1, cv::LINE_AA);
  }
  // Header.
  const std::vector<std::string> regions = regionClassNames(setup.scene());
  auto regionName = [&](int c) { return c >= 0 && size_t(c) < regions.size() ? regions[size_t(c)] : std::string("?"); };
  const StepRecord& s = v.step;
  const std::vector<std::string> lines = {
      "t " + fmt("%.1f", s.t_s) + " s  frame " + std::to_string(s.frame) + "  " + fmt("%.1f", s.distance_m) + " m",
      "error " + fmt("%.2f", s.position_error_m) + " m  " + fmt("%.1f", radToDeg(s.yaw_error_rad)) + " deg  ESS " +
          fmt("%.0f", s.ess),
      "PRec " + regionName(v.place.region_class) + " (true " + regionName(v.place.true_class) + ")",
      "green: detection  magenta: false positive  orange: estimate"};
  for (size_t i = 0; i < lines.size(); ++i) {
    const cv::Point org(6, 16 + int(i) * 16);
    cv::putText(img, lines[i], org, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(img, lines[i], org, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return img;
}

std::vector<std::string> missionOutputNames() {
  return {"gt.tum", "est.tum", "dr.tum", "steps.csv", "metrics.json", "map.png", "errors.png"};
}

void writeMissionOutputs(const MissionSetup& setup, const MissionResult& r, StagedOutput& out) {
  writeFileAtomic(out.path("gt.tum"), formatTum(r.truth));
  writeFileAtomic(out.path("est.tum"), formatTum(r.estimate));
  writeFileAtomic(out.path("dr.tum"), formatTum(r.dead_reckoning));
  writeFileAtomic(out.path("steps.csv"), stepsCsv(r));
  writeFileAtomic(out.path("metrics.json"), metricsJson(setup, r).dump(2) + "\n");
  writePng(out.path("map.png"), renderPlot(missionMapPlot(setup, r)), PngOptions{6, false});
  writePng(out.path("errors.png"), missionErrorImage(r), PngOptions{6, false});
}

}  // namespace flsim
