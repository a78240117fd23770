#pragma once
// The interface of a sonar asset detector (SAD). One virtual call per frame, never per box or
// pixel, so a trained network (e.g. a YOLO-OBB model behind an inference runtime) can implement
// it without changing the filter or the mission loop.
#include <string>
#include <vector>

#include "flsim/perception/detection.h"
#include "flsim/perception/perception_input.h"

namespace flsim {

class AssetDetector {
 public:
  virtual ~AssetDetector() = default;
  /// Replaces `out` with the boxes found in `input.frame`. Must be deterministic for a given
  /// input (same frame index, same result) and may be called from one thread at a time.
  virtual void detect(const PerceptionInput& input, std::vector<Detection>& out) const = 0;
  /// Class names; index = class id.
  virtual const std::vector<std::string>& classNames() const = 0;
};

}  // namespace flsim
