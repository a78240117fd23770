#pragma once
// The filter's speed, measured against an in-run baseline: one full update (predict + SAD +
// PRec + normalise + systematic resampling) of N particles, and a bare loop making the N
// projectObb calls a one-detection SAD update implies (the generic Isometry3 path labels use).
#include <cstddef>

#include "flsim/pf/pf_model.h"

namespace flsim {

struct PfBenchResult {
  size_t particles{0};
  int detections{0};               // detections per update (assets in view from the pose)
  bool prec{false};                // whether PRec had a region to boost
  double update_us{0.0};           // [us] median time of one update
  double projectobb_only_us{0.0};  // [us] median time of N projectObb calls
  double checksum{0.0};            // keeps the work observable
};

/// Times `updates` filter updates per round over `rounds` rounds (median reported), with the
/// particles in a 2 m tracking disc around `truth` and, every update, noise-free detections of
/// every asset in view from `truth` plus its PRec region; resampling is forced every update, so
/// the figure is the worst case. Single-threaded.
PfBenchResult benchmarkPfUpdate(const PfModel& model, const Pose2& truth, double z_m, size_t particles, int updates,
                                int rounds);

}  // namespace flsim
