#pragma once
// Runs a fixed sequence of stages over a row of units (the renderer's azimuth sectors) on all
// of the task arena's threads, without a barrier between stages: stage k of a unit starts as
// soon as stage k - 1 is done for the units it reads (a window around it), so a thread that
// finishes a stage early goes on instead of waiting for the slowest.
//
// Each thread owns a block of consecutive units and runs every stage of its block, so the data
// a unit's stages pass on stays in one core's cache. A thread first runs the first stage over
// its block in ascending order; then the later stages in descending order, depth first: each
// time the latest stage that has a unit whose inputs are ready, so a unit's later stage follows
// the stages it reads while their results are still in cache (the renderer's gather of a
// sector right after the leakage of its neighbours: the frame 0.8 % faster than stage after
// stage). The second part starts where the first ended, on the units most recently done, and
// the units at a block's edges, which wait on the neighbouring block, come when that block has
// done them. A thread with nothing left in its block takes the units its owner would reach
// last; a unit whose inputs are not ready yet is passed over for the next one that is.
//
// Which thread runs which unit changes nothing but the timing: each (stage, unit) runs exactly
// once, after the (stage - 1, unit) it reads.
#include <functional>
#include <utility>
#include <vector>

namespace flsim {

class StagePipeline {
 public:
  /// `reads[k][u] = {lo, hi}`: stage k + 1 of unit u reads the results of stage k of units
  /// [lo, hi] (empty if lo > hi). Every stage k + 1 must have one entry per unit.
  StagePipeline(int units, std::vector<std::vector<std::pair<int, int>>> reads);
  /// No units: run() does nothing.
  StagePipeline() = default;

  int units() const { return units_; }
  int stages() const { return int(reads_.size()) + 1; }

  /// Runs stage(k, unit) for every stage k and unit. `seconds`, if given, has one entry per
  /// stage and gets each stage's time added to it: the time the threads spent in the stage
  /// (running it, or waiting for the inputs of the unit they ran next), averaged over the
  /// threads that took part.
  /// If a stage throws, the other threads stop at their next unit and the exception is
  /// rethrown here.
  void run(const std::function<void(int stage, int unit)>& stage, double* seconds = nullptr) const;

  /// As run(), on at most `threads` threads of the caller's task arena (for tests).
  void run(const std::function<void(int stage, int unit)>& stage, int threads, double* seconds) const;

  /// For tests of what a pipeline's stages declare they read: while on, every run() works on
  /// the calling thread alone and runs each (stage, unit) as soon as what it declares it reads
  /// is done, the latest stage first. A stage that reads more than it declares then reads
  /// inputs not yet written, deterministically, and its output differs from a normal run's.
  static void setEagerScheduleForTesting(bool on);

 private:
  int units_{0};
  std::vector<std::vector<std::pair<int, int>>> reads_;
};

}  // namespace flsim
