#pragma once
// Labels measured on a rendered frame: echo pixel counts per instance and the minimum-area
// oriented box of an asset's pixels (DESIGN.md "OBB from pixels").
#include <optional>
#include <vector>

#include <opencv2/core/types.hpp>

#include "flsim/sonar/projection.h"
#include "flsim/sonar/sonar_frame.h"

namespace flsim {

/// Fan pixels per asset (index j counts instance 2 + j), one pass over the instance map.
std::vector<long> assetPixelCounts(const SonarFrame& frame, size_t assets);

/// The minimum-area rectangle of `points` [px] (cv::minAreaRect) in the Obb convention of
/// projectObb: angle in [-pi/2, pi/2) (a box is the same after a half turn), corners cyclic.
Obb minAreaObb(const std::vector<cv::Point2f>& points);

/// The minimum-area rectangle enclosing every fan pixel of `instance_id` (pixel squares, not
/// centres), in the Obb convention of projectObb (angle in [-pi/2, pi/2), corners cyclic).
/// Empty when the instance has fewer than `min_pixels` pixels.
std::optional<Obb> obbFromPixels(const SonarFrame& frame, uint16_t instance_id, long min_pixels = 1);

}  // namespace flsim
