#pragma once
// Small 2-D plotting for reports: line series (with an optional shaded band, e.g. mean +-
// std), scatter points or pose arrows, filled polygons (asset footprints), text; axes with
// ticks at 1-2-5 steps and numeric labels, axis labels, title, legend; optional equal aspect for
// maps. Rendered with OpenCV (anti-aliased lines, Hershey fonts) into an 8-bit BGR image.
// Deterministic: the same Plot gives the same pixels.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "flsim/geometry/pose.h"
#include "flsim/nav/stamped_pose.h"

namespace flsim {

struct Scene;

/// An sRGB colour.
struct Rgb {
  uint8_t r{0}, g{0}, b{0};
};

/// A colour-blind-safe qualitative palette (Okabe-Ito), cycled by index.
Rgb paletteColor(size_t index);

/// A polyline in data units. A NaN in x or y breaks the line.
struct LineSeries {
  std::string label;  // legend entry; empty = not in the legend
  std::vector<double> x, y;
  Rgb color{0, 114, 178};
  double width_px{2.0};  // [px]
  bool dashed{false};
  // Optional shaded band (both empty or both the size of x): drawn under the line.
  std::vector<double> band_low, band_high;
  double band_alpha{0.25};  // [0, 1] opacity of the band
};

/// Points, or pose arrows when `heading_rad` is given (one per point, map-frame angle; arrows
/// point along the heading in data space, so use equal aspect for maps).
struct ScatterSeries {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> heading_rad;  // empty = round markers
  Rgb color{213, 94, 0};
  double size_px{3.0};  // [px] marker radius, or a third of the arrow length
  double alpha{1.0};    // [0, 1] opacity (particle clouds look better translucent)
};

/// A filled polygon in data units with an optional text label at its centroid.
struct PolygonShape {
  std::string label;  // drawn at the centroid; empty = none
  std::vector<Vector2> vertices;
  Rgb fill{160, 160, 160};
  Rgb edge{60, 60, 60};
  double fill_alpha{0.6};  // [0, 1]
};

/// Text at a data position (left-aligned, vertically centred).
struct TextAnnotation {
  double x{0.0}, y{0.0};
  std::string text;
  Rgb color{0, 0, 0};
};

/// Legend corner inside the plot area; kBest picks the corner that hides the least data.
enum class LegendPosition { kBest, kTopRight, kTopLeft, kBottomRight, kBottomLeft, kNone };

/// Everything one plot shows. Ranges default to the data extent plus a 5 % margin (polygons,
/// bands and texts included).
struct Plot {
  std::string title;
  std::string x_label;  // include the unit: "x [m]"
  std::string y_label;
  int width_px{1000};        // >= 200
  int height_px{800};        // >= 150
  bool equal_aspect{false};  // one data unit is as many pixels on both axes (maps)
  bool grid{true};
  std::optional<std::pair<double, double>> x_range, y_range;  // [min, max], min < max
  LegendPosition legend{LegendPosition::kBest};
  std::vector<PolygonShape> polygons;
  std::vector<LineSeries> lines;
  std::vector<ScatterSeries> scatters;
  std::vector<TextAnnotation> texts;
};

/// Renders the plot into a CV_8UC3 (BGR) image of width_px x height_px. Throws Error for
/// inconsistent series (x and y of different sizes, bad band size, bad range, tiny image).
cv::Mat renderPlot(const Plot& plot);

/// Renders and writes a PNG atomically; throws Error naming the path on failure.
void writePlotPng(const std::filesystem::path& path, const Plot& plot);

/// The footprint rectangle of asset `index` of `scene` in the map frame (rotated by its yaw),
/// counter-clockwise from the (-x, -y) corner.
std::vector<Vector2> assetFootprintPolygon(const Scene& scene, size_t index);

/// Adds every asset's footprint to `plot` as a grey polygon labelled with the asset name.
void addAssetFootprints(Plot& plot, const Scene& scene);

/// A line series through the poses' x, y (NaN-free input assumed).
LineSeries poseLine(const std::vector<StampedPose>& poses, const std::string& label, Rgb color, double width_px = 2.0);

/// A top-down map: equal aspect, "x [m]" / "y [m]" axes, every asset footprint, the ground truth
/// (with a pose arrow every `arrow_spacing_m` of path and a start marker) and, when non-null,
/// the dead reckoning dashed. The view is the truth's extent plus `margin_m` on every side
/// (callers adding series outside it widen x_range / y_range).
Plot trajectoryMapPlot(const Scene& scene, const std::vector<StampedPose>& truth,
                       const std::vector<StampedPose>* dead_reckoning, const std::string& title,
                       double arrow_spacing_m = 5.0, double margin_m = 8.0);

}  // namespace flsim
