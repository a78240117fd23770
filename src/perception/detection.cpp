#include "flsim/perception/detection.h"

namespace flsim {

Obb Detection::toObb() const {
  Obb o;
  o.center = center_px;
  o.angle = angle_rad;
  o.size = size_px;
  o.updateCorners();
  return o;
}

}  // namespace flsim
