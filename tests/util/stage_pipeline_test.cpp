// StagePipeline: every (stage, unit) runs once, after the units it reads are through the stage
// before, on any number of threads; stages overlap; an exception in a stage reaches the caller.
#include "flsim/util/stage_pipeline.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "flsim/util/error.h"

namespace flsim {
namespace {

using Reads = std::vector<std::vector<std::pair<int, int>>>;

// Stage k + 1 of unit u reads units [u - w, u + w] of stage k (clipped), as the renderer's do.
Reads windows(int units, std::vector<int> widths) {
  Reads reads;
  for (const int w : widths) {
    reads.emplace_back();
    for (int u = 0; u < units; ++u) reads.back().push_back({std::max(0, u - w), std::min(units - 1, u + w)});
  }
  return reads;
}

// Runs `pipeline` on `threads` threads and checks every call: each (stage, unit) once, and only
// when what it reads is done. Returns, per stage, the number of calls that started before all
// of the previous stage was done (stages overlapping).
std::vector<int> checkedRun(const StagePipeline& pipeline, const Reads& reads, int threads) {
  const int n = pipeline.units(), K = pipeline.stages();
  std::unique_ptr<std::atomic<int>[]> calls(new std::atomic<int>[size_t(n * K)]());
  std::unique_ptr<std::atomic<bool>[]> done(new std::atomic<bool>[size_t(n * K)]());
  std::unique_ptr<std::atomic<int>[]> early(new std::atomic<int>[size_t(K)]());
  std::atomic<int> violations{0};
  tbb::task_arena arena(threads);
  arena.execute([&] {
    pipeline.run(
        [&](int k, int u) {
          calls[size_t(k * n + u)].fetch_add(1);
          if (k > 0) {
            const auto [lo, hi] = reads[size_t(k - 1)][size_t(u)];
            for (int v = lo; v <= hi; ++v)
              if (!done[size_t((k - 1) * n + v)].load()) violations.fetch_add(1);
            bool all = true;
            for (int v = 0; v < n; ++v) all = all && done[size_t((k - 1) * n + v)].load();
            if (!all) early[size_t(k)].fetch_add(1);
          }
          // Some work, uneven across units, so threads drift apart.
          volatile double x = 0.0;
          for (int i = 0; i < 2000 * (1 + (u * 7 + k) % 5); ++i) x = x + 1e-9 * i;
          done[size_t(k * n + u)].store(true);
        },
        threads, nullptr);
  });
  for (int i = 0; i < n * K; ++i) EXPECT_EQ(calls[size_t(i)].load(), 1) << "stage " << i / n << " unit " << i % n;
  EXPECT_EQ(violations.load(), 0);
  std::vector<int> per_stage;
  for (int k = 0; k < K; ++k) per_stage.push_back(early[size_t(k)].load());
  return per_stage;
}

TEST(StagePipeline, RunsEveryStageOfEveryUnitOnceAfterWhatItReads) {
  const Reads reads = windows(32, {3, 1});
  const StagePipeline pipeline(32, reads);
  EXPECT_EQ(pipeline.units(), 32);
  EXPECT_EQ(pipeline.stages(), 3);
  for (const int threads : {1, 2, 3, 4, 8}) {
    SCOPED_TRACE(threads);
    const std::vector<int> early = checkedRun(pipeline, reads, threads);
    if (threads == 1) {
      // One thread: the first stage over every unit, then the later ones depth first (the
      // last stage of the top units before the middle stage of the bottom ones).
      EXPECT_EQ(early[1], 0);
      EXPECT_GT(early[2], 0);
    }
  }
}

TEST(StagePipeline, MoreThreadsThanUnitsAndOneUnit) {
  const Reads reads = windows(3, {5, 0, 1});
  checkedRun(StagePipeline(3, reads), reads, 8);
  const Reads one = windows(1, {0});
  checkedRun(StagePipeline(1, one), one, 2);
  // A unit that reads nothing of the stage before need not wait for it.
  const Reads none(1, std::vector<std::pair<int, int>>(4, {0, -1}));
  checkedRun(StagePipeline(4, none), none, 2);
}

TEST(StagePipeline, HasNoBarrierBetweenStages) {
  // Two threads, 16 units, reads of +-1: the last unit's first stage does not finish until the
  // first unit's second stage has started (the thread of the first block gets there alone),
  // which a barrier between the stages would never allow. A bounded wait keeps a failure from
  // hanging the test.
  constexpr int n = 16;
  const StagePipeline pipeline(n, windows(n, {1}));
  std::atomic<bool> second_started{false}, overlapped{false};
  tbb::task_arena arena(2);
  arena.execute([&] {
    pipeline.run(
        [&](int k, int u) {
          if (k == 1 && u < n / 2) second_started.store(true);
          if (k == 0 && u == n - 1) {
            const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
            while (!second_started.load() && std::chrono::steady_clock::now() < until) std::this_thread::yield();
            overlapped.store(second_started.load());
          }
        },
        2, nullptr);
  });
  EXPECT_TRUE(overlapped.load());
}

TEST(StagePipeline, ReportsTimePerStage) {
  const StagePipeline pipeline(8, windows(8, {1}));
  double seconds[2] = {0.0, 0.0};
  pipeline.run([](int k, int) { std::this_thread::sleep_for(std::chrono::microseconds(k == 0 ? 2000 : 200)); }, 2,
               seconds);
  // 8 units of 2 ms over at most 2 threads: at least 8 ms of stage 0 per thread on average.
  EXPECT_GE(seconds[0], 0.008);
  EXPECT_GT(seconds[1], 0.0);
  EXPECT_GT(seconds[0], seconds[1]);
}

TEST(StagePipeline, AStageThatThrowsStopsTheRunAndReachesTheCaller) {
  const StagePipeline pipeline(16, windows(16, {2, 2}));
  std::atomic<bool> reader_ran{false};
  const auto throwing = [&](int k, int u) {
    if (k == 1 && u == 5) throw std::runtime_error("unit 5 failed");
    if (k == 2 && u >= 3 && u <= 7) reader_ran.store(true);
  };
  for (const int threads : {1, 2}) {
    try {
      pipeline.run(throwing, threads, nullptr);
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "unit 5 failed");
    }
  }
  // Units 3..7 read unit 5 in stage 2, and unit 5's stage 1 never finished: none of them ran.
  EXPECT_FALSE(reader_ran.load());
}

TEST(StagePipeline, EagerScheduleRunsEachUnitAsSoonAsItsReadsAreDone) {
  const StagePipeline pipeline(4, windows(4, {1, 0}));
  std::vector<std::pair<int, int>> order;
  StagePipeline::setEagerScheduleForTesting(true);
  pipeline.run([&](int k, int u) { order.push_back({k, u}); }, 2, nullptr);
  StagePipeline::setEagerScheduleForTesting(false);
  const std::vector<std::pair<int, int>> expected = {{0, 0}, {0, 1}, {1, 0}, {2, 0}, {0, 2}, {1, 1},
                                                     {2, 1}, {0, 3}, {1, 2}, {2, 2}, {1, 3}, {2, 3}};
  EXPECT_EQ(order, expected);
}

TEST(StagePipeline, RejectsReadsThatDoNotFitTheUnits) {
  EXPECT_THROW(StagePipeline(0, {}), Error);
  EXPECT_THROW(StagePipeline(4, Reads{{{0, 0}, {0, 1}}}), Error);   // 2 entries for 4 units
  EXPECT_THROW(StagePipeline(2, Reads{{{0, 0}, {1, 2}}}), Error);   // unit 2 of 2
  EXPECT_THROW(StagePipeline(2, Reads{{{-1, 0}, {0, 1}}}), Error);  // unit -1
  EXPECT_NO_THROW(StagePipeline(2, Reads{{{1, 0}, {0, 1}}}));       // empty
  const StagePipeline empty;
  int calls = 0;
  empty.run([&](int, int) { ++calls; }, 2, nullptr);
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace flsim
