// Scoring a run: samples every metre, success from convergence to the end, accuracy over the
// converged tail, on hand-made records with known answers.
#include "flsim/eval/run_scores.h"

#include <gtest/gtest.h>

#include <cmath>

namespace flsim {
namespace {

// Frames every 0.1 m up to `length_m`; error(d) and yaw(d) give the errors at distance d.
template <typename E, typename Y>
std::vector<StepRecord> records(double length_m, E error, Y yaw) {
  std::vector<StepRecord> s;
  for (int f = 0;; ++f) {
    const double d = 0.1 * f;
    if (d > length_m + 1e-9) break;
    StepRecord r;
    r.frame = size_t(f);
    r.distance_m = d;
    r.position_error_m = error(d);
    r.yaw_error_rad = yaw(d);
    s.push_back(r);
  }
  return s;
}

TEST(RunScores, SamplesTheFirstFrameAtEveryMetre) {
  // Error = distance of the frame: a sample at mark k must read the frame at k (not k - 0.1).
  const auto s = scoreRun(records(
                              10.05, [](double d) { return d; }, [](double) { return 0.0; }),
                          EvalDefinitions{});
  ASSERT_EQ(s.distance_m.size(), 10u);
  for (size_t k = 0; k < 10; ++k) {
    EXPECT_DOUBLE_EQ(s.distance_m[k], double(k + 1));
    EXPECT_NEAR(s.position_error_m[k], double(k + 1), 1e-9);
  }
  EvalDefinitions two;
  two.sample_spacing_m = 2.0;
  EXPECT_EQ(scoreRun(records(
                         10.05, [](double d) { return d; }, [](double) { return 0.0; }),
                     two)
                .distance_m.size(),
            5u);
}

TEST(RunScores, ConvergesAtTheFirstSampleOfTheGoodTail) {
  // 5 m off until 3.5 m, then 0.2 m at odd and 0.4 m at even marks.
  const auto steps = records(
      20.0, [](double d) { return d < 3.5 ? 5.0 : (int(std::lround(d)) % 2 ? 0.2 : 0.4); },
      [](double) { return 0.01; });
  const RunScores s = scoreRun(steps, EvalDefinitions{});
  ASSERT_TRUE(s.success);
  EXPECT_EQ(s.convergence_sample, 3);  // mark 4 m
  EXPECT_DOUBLE_EQ(s.convergence_distance_m, 4.0);
  // Marks 4..20: 9 even (0.4) and 8 odd (0.2).
  const double mean = (9 * 0.4 + 8 * 0.2) / 17.0;
  EXPECT_NEAR(s.accuracy_mean_m, mean, 1e-12);
  const double var = (9 * (0.4 - mean) * (0.4 - mean) + 8 * (0.2 - mean) * (0.2 - mean)) / 17.0;
  EXPECT_NEAR(s.accuracy_std_m, std::sqrt(var), 1e-12);
}

TEST(RunScores, AnExcursionMovesConvergencePastItAndOneAtTheEndFails) {
  auto err = [](double d) { return d > 9.5 && d < 10.5 ? 1.5 : 0.1; };
  const RunScores late = scoreRun(records(20.0, err, [](double) { return 0.0; }), EvalDefinitions{});
  ASSERT_TRUE(late.success);
  EXPECT_DOUBLE_EQ(late.convergence_distance_m, 11.0);
  const RunScores end = scoreRun(records(
                                     20.0, [](double d) { return d > 19.5 ? 1.2 : 0.1; }, [](double) { return 0.0; }),
                                 EvalDefinitions{});
  EXPECT_FALSE(end.success);
  EXPECT_EQ(end.convergence_sample, -1);
  EXPECT_EQ(end.convergence_distance_m, -1.0);
  EXPECT_EQ(end.accuracy_mean_m, -1.0);
}

TEST(RunScores, TheYawBoundCountsBothSigns) {
  const auto steps = records(
      10.0, [](double) { return 0.1; }, [](double d) { return d > 8.5 ? -0.15 : 0.05; });
  EXPECT_FALSE(scoreRun(steps, EvalDefinitions{}).success);
  EvalDefinitions loose;
  loose.success_yaw_rad = 0.2;
  EXPECT_TRUE(scoreRun(steps, loose).success);
  EvalDefinitions tight;
  tight.success_error_m = 0.05;  // the position bound is strict too
  EXPECT_FALSE(scoreRun(steps, tight).success);
}

TEST(RunScores, AMissionShorterThanOneSpacingHasNoSamples) {
  const RunScores s = scoreRun(records(
                                   0.95, [](double) { return 0.0; }, [](double) { return 0.0; }),
                               EvalDefinitions{});
  EXPECT_TRUE(s.distance_m.empty());
  EXPECT_FALSE(s.success);
  EXPECT_FALSE(scoreRun({}, EvalDefinitions{}).success);
}

}  // namespace
}  // namespace flsim
