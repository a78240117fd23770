#include "flsim/nav/trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "flsim/nav/mission.h"
#include "flsim/scene/scene.h"
#include "flsim/util/error.h"

namespace flsim {
namespace {

// Share of each limit the planner uses. The speed profile is computed on a discrete grid with
// numerical yaw derivatives; the margin keeps the sampled trajectory strictly inside the limits.
constexpr double kMargin = 0.97;
// Arc-length step of the speed-profile grid [m].
constexpr double kGridStep = 0.02;
// Shorter transits and smaller turns are skipped [m, rad].
constexpr double kMinTransit = 1e-3;
constexpr double kMinTurn = 1e-6;
// Horizontal clearance [m] the vehicle keeps from any asset it is not above (its hull is about
// 1.5 m long; its reference point is the centre).
constexpr double kCollisionClearance = 1.0;
// Vertical margin [m]: an asset whose top is this far below the vehicle is flown over safely.
constexpr double kOverflightMargin = 0.5;

Vector2 rotate(const Vector2& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// Unwraps `angle` to the branch nearest `reference`.
double nearestBranch(double angle, double reference) {
  return reference + wrapAngle(angle - reference);
}

// ---------------------------------------------------------------------------------------------
// Geometry of an inspection loop: a rounded rectangle whose straight sides lie at the standoff
// from the asset's footprint (half extents hx, hy in the asset frame) and whose corners are
// quarter circles of radius r <= standoff centred at (+-cx, +-cy), cx = hx + standoff - r.
// Counter-clockwise arc length s from the point (cx + r, -cy).
struct LoopGeometry {
  double cx{0.0}, cy{0.0}, r{1.0};
  double perimeter() const { return 4.0 * cx + 4.0 * cy + 2.0 * kPi * r; }

  // Point, unit tangent (counter-clockwise) and curvature at arc length s, in the asset frame.
  void eval(double s, Vector2& p, Vector2& t, double& curvature) const {
    const double P = perimeter();
    s = std::fmod(s, P);
    if (s < 0.0) s += P;
    const double arc = 0.5 * kPi * r;
    for (int k = 0; k < 4; ++k) {
      const Vector2 n = rotate({1.0, 0.0}, 0.5 * kPi * k);  // outward normal of side k
      const Vector2 a = rotate({0.0, 1.0}, 0.5 * kPi * k);  // travel direction along side k
      const double c_along = (k % 2 == 0) ? cy : cx;
      const double c_normal = (k % 2 == 0) ? cx : cy;
      const double side = 2.0 * c_along;
      if (s <= side) {
        p = n * (c_normal + r) + a * (s - c_along);
        t = a;
        curvature = 0.0;
        return;
      }
      s -= side;
      if (s <= arc || k == 3) {  // k == 3 absorbs rounding at the end of the loop
        const double phi = std::min(s / r, 0.5 * kPi);
        const Vector2 centre = n * c_normal + a * c_along;
        p = centre + r * (std::cos(phi) * n + std::sin(phi) * a);
        t = -std::sin(phi) * n + std::cos(phi) * a;
        curvature = 1.0 / r;
        return;
      }
      s -= arc;
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Motion primitives. Each starts and ends at rest; `eval` gives the state at local time tau.
struct State {
  Vector2 p{0.0, 0.0};
  double yaw{0.0};  // continuous
  Vector2 v_world{0.0, 0.0};
  double yaw_rate{0.0};
  double s{0.0};  // path length within the primitive
};

// Turn in place from yaw0 by delta with a trapezoidal (or triangular) yaw-rate profile.
struct Turn {
  Vector2 p;
  double yaw0{0.0}, delta{0.0};
  double w_max{0.0}, a_max{0.0};  // used peak rate and acceleration
  double t_acc{0.0}, t_coast{0.0};

  Turn(Vector2 at, double from, double by, const MotionLimits& lim) : p(std::move(at)), yaw0(from), delta(by) {
    a_max = lim.max_turn_accel_rad_s2 * kMargin;
    const double w_lim = lim.max_turn_rate_rad_s * kMargin;
    const double mag = std::abs(delta);
    if (mag * a_max >= w_lim * w_lim) {
      w_max = w_lim;
      t_acc = w_lim / a_max;
      t_coast = (mag - w_lim * t_acc) / w_lim;
    } else {
      w_max = std::sqrt(mag * a_max);
      t_acc = w_max / a_max;
      t_coast = 0.0;
    }
  }
  double duration() const { return 2.0 * t_acc + t_coast; }
  State eval(double tau) const {
    tau = std::clamp(tau, 0.0, duration());
    const double sign = delta >= 0.0 ? 1.0 : -1.0;
    double angle = 0.0, rate = 0.0;
    if (tau < t_acc) {
      angle = 0.5 * a_max * tau * tau;
      rate = a_max * tau;
    } else if (tau < t_acc + t_coast) {
      angle = 0.5 * a_max * t_acc * t_acc + w_max * (tau - t_acc);
      rate = w_max;
    } else {
      const double r = duration() - tau;
      angle = std::abs(delta) - 0.5 * a_max * r * r;
      rate = a_max * r;
    }
    State st;
    st.p = p;
    st.yaw = yaw0 + sign * angle;
    st.yaw_rate = sign * rate;
    return st;
  }
};

// A path flown with a speed profile: a straight line (yaw along the travel direction) or an
// inspection loop (yaw towards the asset origin).
struct PathMotion {
  enum class Kind { kLine, kLoop } kind{Kind::kLine};
  // line
  Vector2 a{0.0, 0.0}, dir{1.0, 0.0};
  double line_yaw{0.0};
  // loop
  Pose2 asset;
  LoopGeometry loop;
  double s0{0.0};     // loop arc length where the motion starts
  double sense{1.0};  // +1 counter-clockwise, -1 clockwise
  double length{0.0};
  double yaw_start{0.0};  // continuous yaw at s = 0 (branch reference)

  // Speed profile on the grid s_i = i * ds.
  double ds{kGridStep};
  std::vector<double> v, t, yaw;  // speed, time and continuous yaw at grid points

  void geometry(double s, Vector2& p, Vector2& tangent, double& curvature) const {
    if (kind == Kind::kLine) {
      p = a + dir * s;
      tangent = dir;
      curvature = 0.0;
      return;
    }
    Vector2 pa, ta;
    loop.eval(s0 + sense * s, pa, ta, curvature);
    p = Vector2(asset.x, asset.y) + rotate(pa, asset.yaw);
    tangent = sense * rotate(ta, asset.yaw);
  }
  // Raw (wrapped) yaw and its arc-length derivative at a point with a tangent.
  void yawAt(const Vector2& p, const Vector2& tangent, double& psi, double& dpsi_ds) const {
    if (kind == Kind::kLine) {
      psi = line_yaw;
      dpsi_ds = 0.0;
      return;
    }
    const Vector2 r(asset.x - p.x(), asset.y - p.y());  // towards the asset
    psi = std::atan2(r.y(), r.x());
    // d/ds atan2(r) with dr/ds = -tangent.
    dpsi_ds = (r.y() * tangent.x() - r.x() * tangent.y()) / r.squaredNorm();
  }

  // Builds the grid and the speed profile (forward / backward passes with the acceleration
  // budget shared between centripetal and tangential parts, yaw rate and yaw acceleration caps).
  void plan(double cruise, const MotionLimits& lim) {
    const int n = std::max(1, static_cast<int>(std::ceil(length / kGridStep)));
    ds = length / n;
    std::vector<double> kappa(n + 1), dpsi(n + 1), cap(n + 1);
    yaw.assign(n + 1, 0.0);
    double prev = yaw_start;
    for (int i = 0; i <= n; ++i) {
      Vector2 p, tan;
      double k = 0.0, psi = 0.0, dp = 0.0;
      geometry(i * ds, p, tan, k);
      yawAt(p, tan, psi, dp);
      yaw[i] = nearestBranch(psi, prev);
      prev = yaw[i];
      kappa[i] = k;
      dpsi[i] = dp;
    }
    const double a_max = lim.max_accel_mps2 * kMargin;
    const double w_max = lim.max_turn_rate_rad_s * kMargin;
    const double alpha = lim.max_turn_accel_rad_s2 * kMargin;
    for (int i = 0; i <= n; ++i) {
      // Second yaw derivative from neighbouring grid points (one-sided at the ends).
      const int i0 = std::max(0, i - 1), i1 = std::min(n, i + 1);
      const double d2 = (i1 - i0 == 2) ? (dpsi[i1] - dpsi[i0]) / (2.0 * ds) : (dpsi[i1] - dpsi[i0]) / ds;
      double c = cruise;
      if (std::abs(dpsi[i]) > 0.0) c = std::min(c, w_max / std::abs(dpsi[i]));
      // Half the yaw-acceleration budget for the curvature term psi'' v^2, half for psi' a_t.
      if (std::abs(d2) > 0.0) c = std::min(c, std::sqrt(0.5 * alpha / std::abs(d2)));
      // At most 60 % of the acceleration budget goes to centripetal acceleration.
      if (kappa[i] > 0.0) c = std::min(c, std::sqrt(0.6 * a_max / kappa[i]));
      cap[i] = c;
    }
    auto tangentialBudget = [&](int i, double speed) {
      const double centripetal = kappa[i] * speed * speed;
      double at = std::sqrt(std::max(0.0, a_max * a_max - centripetal * centripetal));
      if (std::abs(dpsi[i]) > 0.0) at = std::min(at, 0.5 * alpha / std::abs(dpsi[i]));
      return at;
    };
    v.assign(n + 1, 0.0);
    for (int i = 0; i < n; ++i) {
      const double at = std::min(tangentialBudget(i, v[i]), tangentialBudget(i + 1, v[i]));
      v[i + 1] = std::min(cap[i + 1], std::sqrt(v[i] * v[i] + 2.0 * at * ds));
    }
    v[n] = 0.0;
    for (int i = n; i > 0; --i) {
      const double at = std::min(tangentialBudget(i, v[i]), tangentialBudget(i - 1, v[i]));
      v[i - 1] = std::min(v[i - 1], std::sqrt(v[i] * v[i] + 2.0 * at * ds));
    }
    v[0] = 0.0;
    t.assign(n + 1, 0.0);
    for (int i = 0; i < n; ++i) {
      const double sum = v[i] + v[i + 1];
      require(sum > 0.0, "trajectory: internal error: zero speed inside a path");
      t[i + 1] = t[i] + 2.0 * ds / sum;
    }
  }
  double duration() const { return t.back(); }

  State eval(double tau) const {
    const int n = static_cast<int>(v.size()) - 1;
    tau = std::clamp(tau, 0.0, duration());
    int i = static_cast<int>(std::upper_bound(t.begin(), t.end(), tau) - t.begin()) - 1;
    i = std::clamp(i, 0, n - 1);
    // Constant acceleration within a grid interval (consistent with the time table).
    const double acc = (v[i + 1] * v[i + 1] - v[i] * v[i]) / (2.0 * ds);
    const double dtau = std::min(tau - t[i], t[i + 1] - t[i]);
    const double speed = std::max(0.0, v[i] + acc * dtau);
    const double s = std::clamp(i * ds + v[i] * dtau + 0.5 * acc * dtau * dtau, i * ds, (i + 1) * ds);
    State st;
    Vector2 tan;
    double k = 0.0, psi = 0.0, dp = 0.0;
    geometry(s, st.p, tan, k);
    yawAt(st.p, tan, psi, dp);
    const double ref = yaw[i] + (yaw[i + 1] - yaw[i]) * ((s - i * ds) / ds);
    st.yaw = nearestBranch(psi, ref);
    st.v_world = tan * speed;
    st.yaw_rate = dp * speed;
    st.s = s;
    return st;
  }
};

struct Primitive {
  int leg{0};
  MotionPhase phase{MotionPhase::kHold};
  bool is_turn{true};
  Turn turn{Vector2::Zero(), 0.0, 0.0, MotionLimits{}};
  PathMotion path;
  double t_start{0.0};
  double distance_start{0.0};

  double duration() const { return is_turn ? turn.duration() : path.duration(); }
  State eval(double tau) const { return is_turn ? turn.eval(tau) : path.eval(tau); }
};

// Builds the primitives of a mission, tracking where the vehicle is after each one.
class Planner {
 public:
  Planner(const Mission& m, const Scene& scene) : mission_(m), scene_(scene) {
    p_ = Vector2(m.start.x, m.start.y);
    yaw_ = m.start.yaw;
  }

  std::vector<Primitive> plan() {
    for (size_t i = 0; i < mission_.legs.size(); ++i) {
      leg_ = static_cast<int>(i);
      const MissionLeg& leg = mission_.legs[i];
      switch (leg.type) {
        case LegType::kInspect:
          inspect(leg);
          break;
        case LegType::kGoto:
          transit(leg.target_m);
          break;
        case LegType::kReturn:
          transit(Vector2(mission_.start.x, mission_.start.y));
          turnTo(mission_.start.yaw);
          break;
      }
    }
    double t = 0.0, dist = 0.0;
    for (Primitive& pr : out_) {
      pr.t_start = t;
      pr.distance_start = dist;
      t += pr.duration();
      if (!pr.is_turn) dist += pr.path.length;
    }
    return std::move(out_);
  }

 private:
  void turnTo(double target_yaw) {
    const double delta = wrapAngle(target_yaw - yaw_);
    if (std::abs(delta) < kMinTurn) return;
    Primitive pr;
    pr.leg = leg_;
    pr.phase = MotionPhase::kTurn;
    pr.is_turn = true;
    pr.turn = Turn(p_, yaw_, delta, mission_.limits);
    yaw_ += delta;
    out_.push_back(std::move(pr));
  }

  void transit(const Vector2& target) {
    const Vector2 d = target - p_;
    const double len = d.norm();
    if (len < kMinTransit) return;
    const double heading = std::atan2(d.y(), d.x());
    turnTo(heading);
    Primitive pr;
    pr.leg = leg_;
    pr.phase = MotionPhase::kTransit;
    pr.is_turn = false;
    pr.path.kind = PathMotion::Kind::kLine;
    pr.path.a = p_;
    pr.path.dir = d / len;
    pr.path.line_yaw = yaw_;
    pr.path.yaw_start = yaw_;
    pr.path.length = len;
    pr.path.plan(mission_.cruise_speed_mps, mission_.limits);
    out_.push_back(std::move(pr));
    p_ = target;
  }

  void inspect(const MissionLeg& leg) {
    const AssetModel& asset = scene_.assets[scene_.assetIndex(leg.asset)];
    const Pose2 X_MA{asset.spec.pose.x, asset.spec.pose.y, asset.spec.pose.yaw};
    LoopGeometry g;
    g.r = leg.corner_radius_m > 0.0 ? leg.corner_radius_m : 0.5 * leg.standoff_m;
    g.cx = 0.5 * asset.footprint_m.x() + leg.standoff_m - g.r;
    g.cy = 0.5 * asset.footprint_m.y() + leg.standoff_m - g.r;
    // Enter the loop at its point nearest the vehicle (a dense scan: the loop is convex, so
    // the straight transit to it never crosses the loop's inside).
    const double P = g.perimeter();
    const Vector2 q = rotate(p_ - Vector2(X_MA.x, X_MA.y), -X_MA.yaw);
    const int steps = std::max(8, static_cast<int>(std::ceil(P / 0.005)));
    double best_s = 0.0, best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < steps; ++i) {
      Vector2 pt, tn;
      double k = 0.0;
      g.eval(P * i / steps, pt, tn, k);
      const double dd = (pt - q).squaredNorm();
      if (dd < best) best = dd, best_s = P * i / steps;
    }
    Vector2 entry_a, tn;
    double k = 0.0;
    g.eval(best_s, entry_a, tn, k);
    const Vector2 entry = Vector2(X_MA.x, X_MA.y) + rotate(entry_a, X_MA.yaw);
    transit(entry);
    p_ = entry;
    turnTo(std::atan2(X_MA.y - entry.y(), X_MA.x - entry.x()));
    Primitive pr;
    pr.leg = leg_;
    pr.phase = MotionPhase::kInspect;
    pr.is_turn = false;
    pr.path.kind = PathMotion::Kind::kLoop;
    pr.path.asset = X_MA;
    pr.path.loop = g;
    pr.path.s0 = best_s;
    pr.path.sense = leg.direction == LoopDirection::kCcw ? 1.0 : -1.0;
    pr.path.length = leg.laps * P;
    pr.path.yaw_start = yaw_;
    pr.path.plan(mission_.cruise_speed_mps, mission_.limits);
    yaw_ = pr.path.yaw.back();
    out_.push_back(std::move(pr));
  }

  const Mission& mission_;
  const Scene& scene_;
  std::vector<Primitive> out_;
  Vector2 p_;
  double yaw_{0.0};
  int leg_{0};
};

// Throws naming the leg when the vehicle would pass through an asset: closer than
// kCollisionClearance to a footprint whose top is not at least kOverflightMargin below it.
void checkClearance(const Mission& mission, const Scene& scene, const Trajectory& traj) {
  for (const AssetModel& a : scene.assets) {
    const double top = a.spec.pose.z + a.mesh.max().cast<double>().z();
    const Pose2 X_MA{a.spec.pose.x, a.spec.pose.y, a.spec.pose.yaw};
    for (const TrajectorySample& s : traj.samples) {
      if (s.z >= top + kOverflightMargin) break;  // z is the same for every sample
      if (distanceToFootprint({s.pose.x, s.pose.y}, X_MA, a.footprint_m) >= kCollisionClearance) continue;
      const MissionLeg& leg = mission.legs[static_cast<size_t>(s.leg)];
      const std::string where = leg.where.empty() ? (mission.source.empty() ? "mission" : mission.source + ":") +
                                                        std::string(" legs[") + std::to_string(s.leg) + "]"
                                                  : leg.where;
      char at[96];
      std::snprintf(at, sizeof at, "(%.1f, %.1f) at t = %.1f s", s.pose.x, s.pose.y, s.t_s);
      throw Error(where + ": the path passes within " + formatNumber(kCollisionClearance) + " m of asset '" +
                  a.spec.name + "' " + at + ", below its top (altitude " + formatNumber(mission.altitude_m) +
                  " m); add a goto waypoint round it or increase the standoff");
    }
  }
}

}  // namespace

Trajectory generateTrajectory(const Mission& mission, const Scene& scene) {
  mission.validate();
  mission.checkAgainst(scene);
  const std::vector<Primitive> prims = Planner(mission, scene).plan();
  double total = 0.0, total_distance = 0.0;
  if (!prims.empty()) {
    total = prims.back().t_start + prims.back().duration();
    total_distance = prims.back().distance_start + (prims.back().is_turn ? 0.0 : prims.back().path.length);
  }

  Trajectory traj;
  traj.dt_s = 1.0 / mission.ins_rate_hz;
  const double z = scene.seabedZ() + mission.altitude_m;
  // Sample times are k * dt (never accumulated), the last one at or after the end.
  const long count = static_cast<long>(std::ceil(total / traj.dt_s - 1e-9)) + 1;
  require(count < 50'000'000, (mission.source.empty() ? std::string("mission") : mission.source) +
                                  ": the mission is too long to sample (" + formatNumber(total) + " s)");
  traj.samples.resize(static_cast<size_t>(count));
  size_t j = 0;
  double last_yaw = mission.start.yaw;
  for (long k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) * traj.dt_s;
    TrajectorySample& out = traj.samples[static_cast<size_t>(k)];
    out.t_s = t;
    out.z = z;
    if (prims.empty()) {
      out.pose = mission.start;
      out.leg = static_cast<int>(mission.legs.size()) - 1;
      continue;
    }
    while (j + 1 < prims.size() && t >= prims[j + 1].t_start) ++j;
    const Primitive& pr = prims[j];
    const double tau = t - pr.t_start;
    const bool after_end = tau > pr.duration();
    const State st = pr.eval(tau);
    out.pose = Pose2{st.p.x(), st.p.y(), nearestBranch(st.yaw, last_yaw)};
    last_yaw = out.pose.yaw;
    const double c = std::cos(out.pose.yaw), s = std::sin(out.pose.yaw);
    out.velocity_body_mps = Vector2(c * st.v_world.x() + s * st.v_world.y(), -s * st.v_world.x() + c * st.v_world.y());
    out.yaw_rate_rad_s = st.yaw_rate;
    out.distance_m = after_end && j + 1 == prims.size() ? total_distance : pr.distance_start + st.s;
    out.leg = pr.leg;
    out.phase = after_end ? MotionPhase::kHold : pr.phase;
  }
  checkClearance(mission, scene, traj);
  return traj;
}

TrajectorySample sampleAt(const Trajectory& trajectory, double t_s) {
  require(!trajectory.samples.empty(), "sampleAt: empty trajectory");
  const auto& S = trajectory.samples;
  if (t_s <= S.front().t_s) return S.front();
  if (t_s >= S.back().t_s) return S.back();
  size_t i = static_cast<size_t>(std::floor(t_s / trajectory.dt_s));
  i = std::min(i, S.size() - 2);
  const TrajectorySample& a = S[i];
  const TrajectorySample& b = S[i + 1];
  const double w = std::clamp((t_s - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0);
  TrajectorySample r = w < 0.5 ? a : b;  // leg and phase of the nearer sample
  r.t_s = t_s;
  r.pose.x = a.pose.x + w * (b.pose.x - a.pose.x);
  r.pose.y = a.pose.y + w * (b.pose.y - a.pose.y);
  r.pose.yaw = a.pose.yaw + w * (b.pose.yaw - a.pose.yaw);
  r.z = a.z + w * (b.z - a.z);
  r.velocity_body_mps = a.velocity_body_mps + w * (b.velocity_body_mps - a.velocity_body_mps);
  r.yaw_rate_rad_s = a.yaw_rate_rad_s + w * (b.yaw_rate_rad_s - a.yaw_rate_rad_s);
  r.distance_m = a.distance_m + w * (b.distance_m - a.distance_m);
  return r;
}

std::vector<StampedPose> toStampedPoses(const Trajectory& trajectory) {
  std::vector<StampedPose> out;
  out.reserve(trajectory.samples.size());
  for (const TrajectorySample& s : trajectory.samples) out.push_back({s.t_s, s.pose, s.z});
  return out;
}

double distanceToFootprint(const Vector2& p, const Pose2& asset, const Vector2& footprint_m) {
  const Vector2 q = rotate(p - Vector2(asset.x, asset.y), -asset.yaw);
  const double dx = std::max(0.0, std::abs(q.x()) - 0.5 * footprint_m.x());
  const double dy = std::max(0.0, std::abs(q.y()) - 0.5 * footprint_m.y());
  return std::hypot(dx, dy);
}

}  // namespace flsim
