#pragma once
// The labels of one rendered dataset image: for every asset its echo pixel count, its OBB from
// pose (projectObb, the paper's method) and from pixels (pixelBoxes == obbFromPixels), both clipped to the
// fan, which of them is written, and the image's place-region class.
//
// Clipping rule (docs/dataset.md): a box is clipped to the fan sector intersected with the image
// rectangle (Sutherland-Hodgman, both convex). When less than `min_visible_fraction` of its area
// is left the object is dropped; otherwise the label is the minimum-area rectangle of the clipped
// polygon (cv::minAreaRect), corners normalised by W and H and clamped to [0, 1].
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "flsim/dataset/dataset_config.h"
#include "flsim/scene/scene.h"
#include "flsim/sonar/projection.h"
#include "flsim/sonar/sonar_frame.h"

namespace flsim {

/// A polygon in fan pixels, vertices in order (either orientation).
using Polygon2 = std::vector<Vector2>;

/// Absolute area [px^2] of a simple polygon (shoelace).
double polygonArea(const Polygon2& polygon);
/// Sutherland-Hodgman: the part of `subject` inside the convex polygon `clip`.
Polygon2 clipToConvex(const Polygon2& subject, const Polygon2& clip);
/// Intersection over union of two convex polygons (0 when either is empty).
double convexIou(const Polygon2& a, const Polygon2& b);
/// The fan sector (apex, arc at R_max over the field of view in `arc_segments` chords)
/// intersected with the image rectangle [0, W] x [0, H]; convex.
Polygon2 fanPolygon(const ProjectionModel& model, int arc_segments = 96);

/// Echo pixel counts and OBBs from pixels of every asset in one pass over the fan instance map.
/// The boxes equal obbFromPixels (labels module) for each asset: the convex hull of a union of
/// pixel squares is the hull of each row's two end squares, so only those corners go to
/// cv::minAreaRect. Assets with fewer than `min_pixels` pixels get no box.
struct PixelBoxes {
  std::vector<long> pixels;              // per asset (instance 2 + j)
  std::vector<std::optional<Obb>> obbs;  // per asset
};
PixelBoxes pixelBoxes(const SonarFrame& frame, size_t assets, long min_pixels);

/// An OBB after clipping.
struct ClippedBox {
  bool kept{false};                     // enough of the box is left
  double visible_fraction{0.0};         // [-] clipped area / box area
  std::array<Vector2, 4> corners_px{};  // [px] label rectangle, cyclic (meaningful when kept)
  std::array<Vector2, 4> corners{};     // [-] the same, normalised to [0, 1]
  Polygon2 polygon;                     // [px] the clipped polygon
};

/// Clips `box` to `region` (a convex polygon) by the rule above. Boxes wholly inside keep their
/// exact corners.
ClippedBox clipBox(const Obb& box, const Polygon2& region, double width_px, double height_px, double min_fraction);

/// Why an asset of an image has no label line.
enum class LabelStatus { kWritten, kTooFewPixels, kClippedAway };
/// "written", "few_pixels", "clipped".
const char* labelStatusName(LabelStatus s);

/// One asset in one image.
struct AssetLabel {
  int asset{0};                         // scene index
  int class_id{0};                      // detector class id
  long pixels{0};                       // echo pixels in the fan instance map
  bool visible{false};                  // pixels >= min_visible_pixels
  Obb obb_pose;                         // from pose (always computed)
  std::optional<Obb> obb_pixels;        // from pixels (visible assets only)
  ClippedBox pose_box;                  // obb_pose clipped
  std::optional<ClippedBox> pixel_box;  // obb_pixels clipped
  LabelStatus status{LabelStatus::kTooFewPixels};
  std::optional<double> iou;  // IoU of the clipped pose and pixel boxes (visible assets)

  /// The clipped box of the configured source.
  const ClippedBox* written(ObbSource source) const {
    return source == ObbSource::kPose ? &pose_box : (pixel_box ? &*pixel_box : nullptr);
  }
};

struct ImageLabels {
  std::vector<AssetLabel> assets;  // every asset of the scene, in scene order
  int region_class{0};             // place-region class id (0 = none)
  int objects{0};                  // label lines written
  bool any_visible{false};         // some asset reached min_visible_pixels
  /// Whether a visible asset got no label line (its box mostly outside the fan): the image would
  /// teach a detector that the asset's echo is background.
  bool unlabelledVisible() const {
    for (const AssetLabel& l : assets)
      if (l.visible && l.status != LabelStatus::kWritten) return true;
    return false;
  }
};

/// Labels frames of one scene and sonar. Construction precomputes the fan polygon and the
/// detector class table; label() is then safe to call from many threads.
class FrameLabeler {
 public:
  FrameLabeler(const Scene& scene, const SonarConfig& sonar, const LabelSpec& spec);

  /// Labels `frame` rendered from X_MS (the sonar pose in the map frame).
  ImageLabels label(const SonarFrame& frame, const Isometry3& X_MS) const;

  /// YOLO OBB label text: one line "class x1 y1 x2 y2 x3 y3 x4 y4" per written object
  /// (normalised, six decimals); empty for an image without objects.
  std::string yoloText(const ImageLabels& labels) const;
  /// DOTA label text: "x1 y1 ... x4 y4 class difficult" in pixels; difficult = 1 when the box
  /// was truncated by the fan or the image border.
  std::string dotaText(const ImageLabels& labels) const;

  /// Detector class names (distinct asset class names in scene order); ids index this list.
  const std::vector<std::string>& detectClasses() const { return detect_classes_; }
  /// Place-region class names (regionClassNames): sorted order == id order.
  const std::vector<std::string>& regionClasses() const { return region_classes_; }
  const Polygon2& fan() const { return fan_; }
  const ProjectionModel& projection() const { return projection_; }
  const LabelSpec& spec() const { return spec_; }

 private:
  const Scene& scene_;
  LabelSpec spec_;
  ProjectionModel projection_;
  Polygon2 fan_;
  std::vector<std::string> detect_classes_;
  std::vector<int> asset_class_;  // asset index -> detector class id
  std::vector<std::string> region_classes_;
};

}  // namespace flsim
