#pragma once
// What perception outputs for one sonar frame: oriented boxes of detected assets (the sonar asset
// detector, SAD, a YOLO-OBB network in the paper) and the recognised place region (PRec, a YOLO
// classifier). Plain values; the particle filter consumes them.
#include <string>
#include <vector>

#include "flsim/geometry/pose.h"
#include "flsim/sonar/projection.h"

namespace flsim {

/// One detected oriented box in the fan image.
struct Detection {
  int class_id{0};              // detector class (detectorClassNames order)
  Vector2 center_px{0.0, 0.0};  // [px] (u, v)
  double angle_rad{0.0};        // [rad] direction of the box's first side, [-pi/2, pi/2)
  Vector2 size_px{0.0, 0.0};    // [px] (along angle, across)
  double score{0.0};            // [0, 1] confidence
  // Ground truth, for evaluation and drawing only (a trained network leaves it at -1; a
  // filter must never read it): the asset index the box came from, -1 for a false positive.
  int source_asset{-1};

  /// The box as an Obb (corners filled; centre_polar and in_view unset).
  Obb toObb() const;
};

/// The place recogniser's answer for one frame.
struct PlaceRecognition {
  int region_class{0};  // regionClassId(asset, region), 0 = none
  double score{0.0};    // [0, 1] confidence
  // Ground truth for evaluation (simulated perception; -1 when unknown): the frame's true class.
  int true_class{-1};
};

}  // namespace flsim
