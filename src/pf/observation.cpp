#include "flsim/pf/observation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "flsim/labels/place_region.h"
#include "flsim/pf/pf_math.h"
#include "flsim/pf/se2_projection.h"
#include "flsim/util/error.h"

namespace flsim {

namespace {

double segmentDistance2(const Vector2& p, const Vector2& a, const Vector2& b) {
  const Vector2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
  return (a + t * ab - p).squaredNorm();
}

}  // namespace

double sadOutOfViewDistance(const ProjectionModel& pm, const ObbMeasurement& d, double eta) {
  // The side edges are straight in the image (a fixed bearing is a line through the apex):
  // exact point-to-segment distance. The R_min and R_max arcs are elliptic when beta_u !=
  // beta_v: the point at the detection's bearing (nearly the foot of the normal).
  const Vector2& c = d.center_px;
  const double th = std::clamp(pixelToPolar(pm, c).azimuth, -pm.half_fov, pm.half_fov);
  double d2 = std::min((polarToPixel(pm, pm.max_range, th) - c).squaredNorm(),
                       (polarToPixel(pm, pm.min_range, th) - c).squaredNorm());
  for (double side : {-pm.half_fov, pm.half_fov})
    d2 = std::min(d2, segmentDistance2(c, polarToPixel(pm, pm.min_range, side), polarToPixel(pm, pm.max_range, side)));
  return eta * d2 + 1.0;
}

double sadDistance(const Obb& predicted, const ObbMeasurement& d, double eta, double out_of_view, double cap) {
  if (!predicted.in_view) return std::min(out_of_view, cap);
  return std::min(
      cap, eta * (predicted.center - d.center_px).squaredNorm() + std::abs(std::sin(predicted.angle - d.angle_rad)));
}

void ObservationScratch::prepare(const ParticleSet& p) {
  const size_t n = p.size();
  cos_yaw.resize(n);
  sin_yaw.resize(n);
  best.resize(n);
  const double* __restrict yaw = p.yaw.data();
  double* __restrict c = cos_yaw.data();
  double* __restrict s = sin_yaw.data();
  for (size_t i = 0; i < n; ++i) sinCos(yaw[i], s[i], c[i]);
}

namespace {

// The SAD distance of one particle for one asset (the inner loop body; inlined).
struct SadTerm {
  double ut, vt;  // detection centre [px]
  double cd, sd;  // cos, sin of the detection angle
  double eta;
  double out_of_view;
  double cap;  // SadParams::cap(), +inf when off
};

inline double sadParticle(const ProjectionModel& pm, const Se2Mount& m, const Se2Asset& a, const SadTerm& t, double x,
                          double y, double z, double c, double s) {
  const Se2Projection pr = projectAssetSe2(pm, m, a, x, y, z, c, s);
  const double eu = pr.u - t.ut, ev = pr.v - t.vt;
  const double n2 = pr.du * pr.du + pr.dv * pr.dv;
  // |sin(delta^ - delta~)| with delta^ = atan2(dv, du); projectObb's angle is 0 for a null
  // direction, and so is this.
  const double ang = n2 > 0.0 ? std::abs(pr.dv * t.cd - pr.du * t.sd) / std::sqrt(n2 > 0.0 ? n2 : 1.0) : std::abs(t.sd);
  const double d = t.eta * (eu * eu + ev * ev) + ang;
  return std::min(pr.in_view ? d : t.out_of_view, t.cap);
}

// With `explained` non-null, also appends for each used detection log(sum_i w_i e^-d_i / sum_i w_i)
// (the weights before that detection); that costs a log-sum per detection plus one, so only
// sensor resetting asks. The log-sum after detection j is the one before detection j + 1.
int sadPass(const PfModel& model, const std::vector<ObbMeasurement>& detections, double z, ParticleSet& p,
            ObservationScratch& sc, std::vector<double>* explained = nullptr) {
  // Local copies of the constants: the compiler then knows the weight stores cannot change
  // them, keeps them in registers and vectorises the particle loops.
  const ProjectionModel pm = model.projection();
  const Se2Mount m = model.se2Mount();
  const double eta = model.params().sad.eta;
  const double cap = model.params().sad.cap();
  const size_t n = p.size();
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict c = sc.cos_yaw.data();
  const double* __restrict s = sc.sin_yaw.data();
  double* __restrict logw = p.logw.data();
  double* __restrict best = sc.best.data();
  double log_sum = std::numeric_limits<double>::quiet_NaN();  // of logw, when `explained` needs it
  int used = 0;
  for (const ObbMeasurement& d : detections) {
    const std::vector<int>& candidates = model.assetsOfClass(d.class_id);
    if (candidates.empty()) continue;
    ++used;
    const SadTerm t{d.center_px.x(),
                    d.center_px.y(),
                    std::cos(d.angle_rad),
                    std::sin(d.angle_rad),
                    eta,
                    sadOutOfViewDistance(pm, d, eta),
                    cap};
    if (candidates.size() == 1 && !explained) {
      const Se2Asset a = model.se2Assets()[size_t(candidates[0])];
      for (size_t i = 0; i < n; ++i) logw[i] -= sadParticle(pm, m, a, t, x[i], y[i], z, c[i], s[i]);
      continue;
    }
    // Several assets share the class: each particle takes the one that explains it best.
    for (size_t k = 0; k < candidates.size(); ++k) {
      const Se2Asset a = model.se2Assets()[size_t(candidates[k])];
      if (k == 0) {
        for (size_t i = 0; i < n; ++i) best[i] = sadParticle(pm, m, a, t, x[i], y[i], z, c[i], s[i]);
      } else {
        for (size_t i = 0; i < n; ++i) best[i] = std::min(best[i], sadParticle(pm, m, a, t, x[i], y[i], z, c[i], s[i]));
      }
    }
    if (explained) {
      if (std::isnan(log_sum)) log_sum = logSumExp(logw, n);
      for (size_t i = 0; i < n; ++i) best[i] = logw[i] - best[i];
      const double after = logSumExp(best, n);
      explained->push_back(after - log_sum);
      log_sum = after;
      for (size_t i = 0; i < n; ++i) logw[i] = best[i];
      continue;
    }
    for (size_t i = 0; i < n; ++i) logw[i] -= best[i];
  }
  return used;
}

bool precPass(const PfModel& model, int region_class, ParticleSet& p, ObservationScratch& sc) {
  if (region_class <= 0) return false;
  const size_t j = regionClassAsset(region_class);
  require(j < model.assets().size(), "pf: region class " + std::to_string(region_class) + " names asset " +
                                         std::to_string(j) + ", but the map has " +
                                         std::to_string(model.assets().size()) + " assets");
  const int region = regionClassRegion(region_class);
  const Se2Asset a = model.se2Assets()[j];
  const Se2Mount m = model.se2Mount();
  const double r2max = model.projection().max_range * model.projection().max_range;
  const double log_alpha = std::log(model.params().prec.alpha);
  const size_t n = p.size();
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict c = sc.cos_yaw.data();
  const double* __restrict s = sc.sin_yaw.data();
  double* __restrict logw = p.logw.data();
  // Region r is theta* in [-pi/4 + r pi/2, pi/4 + r pi/2): rotating p_A by -r quarter turns
  // (exact: swaps and negations) maps it to region 0, -X <= Y < X.
  const double qxx = region == 0 ? 1.0 : region == 2 ? -1.0 : 0.0;  // X = qxx ax + qxy ay
  const double qxy = region == 1 ? 1.0 : region == 3 ? -1.0 : 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double sx = x[i] + c[i] * m.tx - s[i] * m.ty, sy = y[i] + s[i] * m.tx + c[i] * m.ty;
    const double dx = sx - a.px, dy = sy - a.py;
    const double ax = a.r00 * dx + a.r10 * dy, ay = a.r01 * dx + a.r11 * dy;
    const double X = qxx * ax + qxy * ay, Y = qxx * ay - qxy * ax;
    const bool in = (dx * dx + dy * dy <= r2max) & (Y >= -X) & (Y < X);
    logw[i] += in ? log_alpha : 0.0;
  }
  return true;
}

}  // namespace

int observeSad(const PfModel& model, const std::vector<ObbMeasurement>& detections, double z_m, ParticleSet& p,
               ObservationScratch& scratch) {
  if (detections.empty()) return 0;
  scratch.prepare(p);
  return sadPass(model, detections, z_m, p, scratch);
}

int observeSadExplained(const PfModel& model, const std::vector<ObbMeasurement>& detections, double z_m, ParticleSet& p,
                        ObservationScratch& scratch, std::vector<double>& log_explained) {
  log_explained.clear();
  if (detections.empty()) return 0;
  scratch.prepare(p);
  return sadPass(model, detections, z_m, p, scratch, &log_explained);
}

bool observePrec(const PfModel& model, int region_class, ParticleSet& p, ObservationScratch& scratch) {
  if (region_class <= 0) return false;
  scratch.prepare(p);
  return precPass(model, region_class, p, scratch);
}

int observe(const PfModel& model, const std::vector<ObbMeasurement>& detections, double z_m, int region_class,
            ParticleSet& p, ObservationScratch& scratch, bool* prec_applied) {
  const bool prec = region_class > 0;
  if (prec_applied) *prec_applied = false;
  if (detections.empty() && !prec) return 0;
  scratch.prepare(p);
  const int used = detections.empty() ? 0 : sadPass(model, detections, z_m, p, scratch);
  const bool applied = prec && precPass(model, region_class, p, scratch);
  if (prec_applied) *prec_applied = applied;
  return used;
}

bool particleInRegion(const PfModel& model, double x, double y, double yaw, int region_class) {
  if (region_class <= 0) return false;
  const size_t j = regionClassAsset(region_class);
  if (j >= model.assets().size()) return false;
  const Vector3 sonar = Pose2{x, y, yaw}.toIsometry(0.0) * model.mount().translation();
  return inRegion(sonar.x(), sonar.y(), model.assets()[j].X_MA, regionClassRegion(region_class),
                  model.projection().max_range);
}

}  // namespace flsim
