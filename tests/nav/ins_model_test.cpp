// INS/DVL model: noise and bias statistics against the configuration, dead reckoning exact
// without noise and drifting as documented with it, determinism per seed.
#include "flsim/nav/ins_model.h"

#include <gtest/gtest.h>

#include <cstring>

#include "flsim/nav/dead_reckoning.h"
#include "flsim/nav/mission.h"
#include "flsim/nav/trajectory.h"
#include "flsim/util/error.h"
#include "nav_test_util.h"

namespace flsim {
namespace {

// A vehicle moving straight ahead at constant speed (simple ground truth for statistics).
Trajectory straightLine(size_t n, double dt, double speed) {
  Trajectory t;
  t.dt_s = dt;
  t.samples.resize(n);
  for (size_t k = 0; k < n; ++k) {
    TrajectorySample& s = t.samples[k];
    s.t_s = k * dt;
    s.pose = Pose2{speed * k * dt, 0.0, 0.0};
    s.z = -27.0;
    s.velocity_body_mps = Vector2(speed, 0.0);
    s.distance_m = speed * k * dt;
  }
  return t;
}

struct Moments {
  double mean{0.0}, std{0.0};
};
Moments moments(const std::vector<double>& v) {
  Moments m;
  for (double x : v) m.mean += x;
  m.mean /= v.size();
  for (double x : v) m.std += (x - m.mean) * (x - m.mean);
  m.std = std::sqrt(m.std / (v.size() - 1));
  return m;
}

TEST(InsModel, WhiteNoiseMatchesTheConfiguration) {
  InsConfig c;
  c.velocity_bias_mps = 0.0;
  c.heading_bias_rad = 0.0;
  c.velocity_noise_mps = 0.02;
  c.heading_noise_rad = degToRad(0.5);
  c.depth_noise_m = 0.03;
  c.altitude_noise_m = 0.07;
  const size_t n = 40000;
  const Trajectory t = straightLine(n, 0.05, 0.5);
  const std::vector<InsSample> m = simulateIns(t, c, 7, -30.0);
  std::vector<double> eu, ev, eh, ed, ea;
  for (size_t k = 0; k < n; ++k) {
    eu.push_back(m[k].velocity_body_mps.x() - 0.5);
    ev.push_back(m[k].velocity_body_mps.y());
    eh.push_back(m[k].heading_rad);
    ed.push_back(m[k].depth_m - 27.0);
    ea.push_back(m[k].altitude_m - 3.0);
  }
  const double tol = 4.0 / std::sqrt(static_cast<double>(n));  // 4 standard errors of the mean
  struct Case {
    const char* name;
    const std::vector<double>& e;
    double sigma;
  };
  for (const Case& cs : {Case{"surge", eu, c.velocity_noise_mps}, Case{"sway", ev, c.velocity_noise_mps},
                         Case{"heading", eh, c.heading_noise_rad}, Case{"depth", ed, c.depth_noise_m},
                         Case{"altitude", ea, c.altitude_noise_m}}) {
    const Moments mo = moments(cs.e);
    EXPECT_NEAR(mo.mean, 0.0, tol * cs.sigma) << cs.name;
    EXPECT_NEAR(mo.std, cs.sigma, 0.03 * cs.sigma) << cs.name;
  }
  // Surge and sway noise are independent.
  double cov = 0.0;
  for (size_t k = 0; k < n; ++k) cov += eu[k] * ev[k];
  EXPECT_NEAR(cov / n / (c.velocity_noise_mps * c.velocity_noise_mps), 0.0, 0.03);
}

TEST(InsModel, BiasIsGaussMarkovWithTheConfiguredStdAndCorrelationTime) {
  InsConfig c;
  c.velocity_noise_mps = 0.0;
  c.heading_noise_rad = 0.0;
  c.velocity_bias_mps = 0.004;
  c.velocity_bias_tau_s = 20.0;
  c.heading_bias_rad = degToRad(0.2);
  c.heading_bias_tau_s = 20.0;
  const double dt = 0.1;
  const size_t lag = 200;  // = tau / dt
  const Trajectory t = straightLine(2 * lag + 1, dt, 0.5);
  std::vector<double> b0, b_tau, b_2tau, h0, h_tau;
  const int seeds = 1500;
  for (int seed = 0; seed < seeds; ++seed) {
    const std::vector<InsSample> m = simulateIns(t, c, seed, -30.0);
    b0.push_back(m[0].velocity_body_mps.x() - 0.5);
    b_tau.push_back(m[lag].velocity_body_mps.x() - 0.5);
    b_2tau.push_back(m[2 * lag].velocity_body_mps.y());
    h0.push_back(m[0].heading_rad);
    h_tau.push_back(m[lag].heading_rad);
  }
  // Stationary: the same spread at every time, across seeds.
  EXPECT_NEAR(moments(b0).std, c.velocity_bias_mps, 0.06 * c.velocity_bias_mps);
  EXPECT_NEAR(moments(b_tau).std, c.velocity_bias_mps, 0.06 * c.velocity_bias_mps);
  EXPECT_NEAR(moments(b_2tau).std, c.velocity_bias_mps, 0.06 * c.velocity_bias_mps);
  EXPECT_NEAR(moments(h0).std, c.heading_bias_rad, 0.06 * c.heading_bias_rad);
  EXPECT_NEAR(moments(b0).mean, 0.0, 4.0 * c.velocity_bias_mps / std::sqrt(seeds));
  // Correlation at one correlation time is exp(-1).
  double corr = 0.0, hcorr = 0.0;
  for (int i = 0; i < seeds; ++i) corr += b0[i] * b_tau[i], hcorr += h0[i] * h_tau[i];
  corr /= seeds * c.velocity_bias_mps * c.velocity_bias_mps;
  hcorr /= seeds * c.heading_bias_rad * c.heading_bias_rad;
  EXPECT_NEAR(corr, std::exp(-1.0), 0.07);
  EXPECT_NEAR(hcorr, std::exp(-1.0), 0.07);
}

TEST(InsModel, IncrementsCarryTheVelocityAndHeadingErrors) {
  InsConfig c;
  const Trajectory t = straightLine(100, 0.05, 0.5);
  const std::vector<InsSample> m = simulateIns(t, c, 3, -30.0);
  EXPECT_EQ(m[0].increment.x, 0.0);
  EXPECT_EQ(m[0].increment.yaw, 0.0);
  for (size_t k = 1; k < m.size(); ++k) {
    // Straight ahead at yaw 0: increment = dt * measured velocity, dyaw = heading difference.
    EXPECT_NEAR(m[k].increment.x, 0.05 * m[k].velocity_body_mps.x(), 1e-12);
    EXPECT_NEAR(m[k].increment.y, 0.05 * m[k].velocity_body_mps.y(), 1e-12);
    EXPECT_NEAR(m[k].increment.yaw, m[k].heading_rad - m[k - 1].heading_rad, 1e-15);
  }
}

TEST(DeadReckoning, IsExactWithoutErrors) {
  const Scene scene = test::makeTestScene();
  const Mission mission = test::makeTestMission();
  const Trajectory t = generateTrajectory(mission, scene);
  InsConfig perfect;
  perfect.velocity_noise_mps = perfect.velocity_bias_mps = 0.0;
  perfect.heading_noise_rad = perfect.heading_bias_rad = 0.0;
  perfect.depth_noise_m = perfect.altitude_noise_m = 0.0;
  const std::vector<InsSample> m = simulateIns(t, perfect, 1, scene.seabedZ());
  const std::vector<StampedPose> dr = deadReckon(mission.start, m);
  const DriftStats d = measureDrift(t, dr);
  EXPECT_LT(d.max_error_m, 1e-9);
  EXPECT_LT(d.max_yaw_error_rad, 1e-12);
  EXPECT_NEAR(dr.back().z, t.samples.back().z, 1e-12);
  EXPECT_NEAR(m.back().altitude_m, mission.altitude_m, 1e-12);
}

TEST(DeadReckoning, DriftsAFewTenthsOfAPercentOfDistanceOnTheShippedMissions) {
  const Scene scene = loadScene(std::string(FLSIM_SOURCE_DIR) + "/scenes/plant.yaml");
  double sum = 0.0, lo = 1e9, hi = 0.0, yaw = 0.0;
  int runs = 0;
  for (int i = 1; i <= 3; ++i) {
    const Mission m = loadMission(std::string(FLSIM_SOURCE_DIR) + "/scenes/mission" + std::to_string(i) + ".yaml");
    const Trajectory t = generateTrajectory(m, scene);
    for (uint64_t seed = 1; seed <= 10; ++seed) {
      const DriftStats d = measureDrift(t, deadReckon(m.start, simulateIns(t, m.ins, seed, scene.seabedZ())));
      sum += d.max_error_percent, ++runs;
      lo = std::min(lo, d.max_error_percent), hi = std::max(hi, d.max_error_percent);
      EXPECT_LT(d.max_yaw_error_rad, degToRad(1.0));
      yaw = std::max(yaw, d.max_yaw_error_rad);
    }
  }
  const double mean = sum / runs;
  std::printf(
      "dead-reckoning drift over %d runs: mean %.3f %%, min %.3f %%, max %.3f %% of distance; max yaw error %.3f deg\n",
      runs, mean, lo, hi, radToDeg(yaw));
  EXPECT_GE(mean, 0.2);
  EXPECT_LE(mean, 0.5);
  EXPECT_GT(lo, 0.03);  // every run drifts ...
  EXPECT_LT(hi, 1.0);   // ... and none wildly
}

TEST(InsModel, SameSeedSameMeasurementsDifferentSeedDifferent) {
  const Scene scene = test::makeTestScene();
  const Mission mission = test::makeTestMission();
  const Trajectory t = generateTrajectory(mission, scene);
  const std::vector<InsSample> a = simulateIns(t, mission.ins, 11, -30.0);
  const std::vector<InsSample> b = simulateIns(t, mission.ins, 11, -30.0);
  const std::vector<InsSample> c = simulateIns(t, mission.ins, 12, -30.0);
  ASSERT_EQ(a.size(), b.size());
  size_t differ = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(std::memcmp(&a[k].increment, &b[k].increment, sizeof(Pose2)), 0) << k;
    ASSERT_EQ(a[k].velocity_body_mps, b[k].velocity_body_mps) << k;
    ASSERT_EQ(a[k].heading_rad, b[k].heading_rad) << k;
    differ += a[k].velocity_body_mps != c[k].velocity_body_mps ? 1 : 0;
  }
  EXPECT_EQ(differ, a.size());
  const std::vector<StampedPose> da = deadReckon(mission.start, a), dc = deadReckon(mission.start, c);
  EXPECT_GT(std::hypot(da.back().pose.x - dc.back().pose.x, da.back().pose.y - dc.back().pose.y), 1e-3);
}

TEST(InsModel, RejectsBadConfiguration) {
  InsConfig c;
  c.velocity_bias_tau_s = 0.0;
  try {
    c.validate("m.yaml: ins");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml: ins.velocity_bias_tau_s: must be > 0, got 0"), std::string::npos)
        << e.what();
  }
  c = InsConfig{};
  c.depth_noise_m = std::nan("");
  EXPECT_THROW(c.validate("ins"), Error);
}

}  // namespace
}  // namespace flsim
