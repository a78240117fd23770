#pragma once
// What a perception module sees for one frame.
#include <cstdint>
#include <vector>

#include "flsim/geometry/pose.h"
#include "flsim/sonar/sonar_frame.h"

namespace flsim {

/// One frame handed to perception. A network looks at `frame` only. The simulated
/// implementations also read the true sonar pose (that is how they produce the labels a trained
/// detector reproduces); nothing downstream of perception may.
struct PerceptionInput {
  const SonarFrame* frame{nullptr};            // the rendered frame (fan images and instance map)
  Isometry3 X_MS_true{Isometry3::Identity()};  // true sonar pose (simulation only)
  uint64_t frame_index{0};                     // frame counter of the run: keys the per-frame random streams
  double time_s{0.0};                          // [s] mission time of the frame
  // Optional: assetPixelCounts(*frame, assets), when the caller has it already (one pass over
  // the instance map instead of one per perception module). Null = count here.
  const std::vector<long>* asset_pixels{nullptr};
};

}  // namespace flsim
