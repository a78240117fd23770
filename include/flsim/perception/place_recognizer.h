#pragma once
// The interface of a place recogniser (PRec): which region of which asset the sonar is looking
// at, or none. One virtual call per frame.
#include "flsim/perception/detection.h"
#include "flsim/perception/perception_input.h"

namespace flsim {

class PlaceRecognizer {
 public:
  virtual ~PlaceRecognizer() = default;
  /// The region class of `input.frame` (regionClassId, 0 = none). Deterministic per input.
  virtual PlaceRecognition recognize(const PerceptionInput& input) const = 0;
};

}  // namespace flsim
