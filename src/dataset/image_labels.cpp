#include "flsim/dataset/image_labels.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "flsim/labels/obb_from_pixels.h"
#include "flsim/labels/place_region.h"

namespace flsim {

double polygonArea(const Polygon2& p) {
  double a = 0.0;
  for (size_t i = 0, n = p.size(); i < n; ++i) {
    const Vector2& u = p[i];
    const Vector2& v = p[(i + 1) % n];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * std::abs(a);
}

namespace {

double cross(const Vector2& a, const Vector2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double signedArea(const Polygon2& p) {
  double a = 0.0;
  for (size_t i = 0, n = p.size(); i < n; ++i) a += cross(p[i], p[(i + 1) % n]);
  return 0.5 * a;
}

}  // namespace

Polygon2 clipToConvex(const Polygon2& subject, const Polygon2& clip) {
  if (subject.size() < 3 || clip.size() < 3) return {};
  // Inside = on the interior side of every clip edge, whichever way the clip polygon winds.
  const double orientation = signedArea(clip) >= 0.0 ? 1.0 : -1.0;
  Polygon2 out = subject, in;
  for (size_t e = 0, n = clip.size(); e < n && !out.empty(); ++e) {
    const Vector2& a = clip[e];
    const Vector2 edge = clip[(e + 1) % n] - a;
    auto side = [&](const Vector2& p) { return orientation * cross(edge, p - a); };
    in.swap(out);
    out.clear();
    for (size_t i = 0, m = in.size(); i < m; ++i) {
      const Vector2& p = in[i];
      const Vector2& q = in[(i + 1) % m];
      const double sp = side(p), sq = side(q);
      if (sp >= 0.0) out.push_back(p);
      if ((sp >= 0.0) != (sq >= 0.0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
    }
  }
  return out.size() >= 3 ? out : Polygon2{};
}

double convexIou(const Polygon2& a, const Polygon2& b) {
  const double aa = polygonArea(a), ab = polygonArea(b);
  if (aa <= 0.0 || ab <= 0.0) return 0.0;
  const double inter = polygonArea(clipToConvex(a, b));
  return inter / (aa + ab - inter);
}

Polygon2 fanPolygon(const ProjectionModel& m, int arc_segments) {
  Polygon2 fan;
  fan.push_back(polarToPixel(m, 0.0, 0.0));
  for (int i = 0; i <= arc_segments; ++i) {
    const double theta = -m.half_fov + 2.0 * m.half_fov * i / arc_segments;
    fan.push_back(polarToPixel(m, m.max_range, theta));
  }
  const Polygon2 rect{{0.0, 0.0}, {m.width, 0.0}, {m.width, m.height}, {0.0, m.height}};
  return clipToConvex(fan, rect);
}

ClippedBox clipBox(const Obb& box, const Polygon2& region, double width, double height, double min_fraction) {
  ClippedBox c;
  const Polygon2 poly(box.corners.begin(), box.corners.end());
  const double area = polygonArea(poly);
  if (!(area > 0.0)) return c;
  c.polygon = clipToConvex(poly, region);
  c.visible_fraction = std::min(1.0, polygonArea(c.polygon) / area);
  if (c.visible_fraction < min_fraction || c.polygon.empty()) return c;
  c.kept = true;
  if (c.visible_fraction >= 1.0 - 1e-9) {
    c.corners_px = box.corners;
  } else {
    std::vector<cv::Point2f> pts;
    pts.reserve(c.polygon.size());
    for (const auto& p : c.polygon) pts.emplace_back(float(p.x()), float(p.y()));
    c.corners_px = minAreaObb(pts).corners;
  }
  for (size_t i = 0; i < 4; ++i)
    c.corners[i] =
        Vector2(std::clamp(c.corners_px[i].x() / width, 0.0, 1.0), std::clamp(c.corners_px[i].y() / height, 0.0, 1.0));
  return c;
}

PixelBoxes pixelBoxes(const SonarFrame& f, size_t assets, long min_pixels) {
  PixelBoxes out;
  out.pixels.assign(assets, 0);
  out.obbs.assign(assets, std::nullopt);
  if (assets == 0) return out;
  // Per asset and row: first and last column holding the asset (-1: none).
  const int H = f.height, W = f.width;
  std::vector<int> first(assets * size_t(H), -1), last(assets * size_t(H), -1);
  for (int v = 0; v < H; ++v) {
    const uint16_t* row = f.fan_instance.data() + size_t(v) * size_t(W);
    for (int u = 0; u < W; ++u) {
      const unsigned j = unsigned(row[u]) - 2u;  // wraps for 0 (no echo) and 1 (seabed)
      if (j >= assets) continue;
      ++out.pixels[j];
      int& a = first[j * size_t(H) + size_t(v)];
      if (a < 0) a = u;
      last[j * size_t(H) + size_t(v)] = u;
    }
  }
  std::vector<cv::Point2f> pts;
  for (size_t j = 0; j < assets; ++j) {
    if (out.pixels[j] < std::max(1L, min_pixels)) continue;
    pts.clear();
    for (int v = 0; v < H; ++v) {
      const int a = first[j * size_t(H) + size_t(v)];
      if (a < 0) continue;
      const int b = last[j * size_t(H) + size_t(v)];
      pts.emplace_back(float(a), float(v));
      pts.emplace_back(float(a), float(v + 1));
      pts.emplace_back(float(b + 1), float(v));
      pts.emplace_back(float(b + 1), float(v + 1));
    }
    out.obbs[j] = minAreaObb(pts);  // the same conversion as obbFromPixels
  }
  return out;
}

const char* labelStatusName(LabelStatus s) {
  switch (s) {
    case LabelStatus::kWritten:
      return "written";
    case LabelStatus::kTooFewPixels:
      return "few_pixels";
    case LabelStatus::kClippedAway:
      return "clipped";
  }
  return "?";
}

FrameLabeler::FrameLabeler(const Scene& scene, const SonarConfig& sonar, const LabelSpec& spec)
    : scene_(scene), spec_(spec), projection_(sonar), fan_(fanPolygon(projection_)) {
  for (const auto& a : scene.assets) {
    const auto it = std::find(detect_classes_.begin(), detect_classes_.end(), a.spec.class_name);
    asset_class_.push_back(int(it - detect_classes_.begin()));
    if (it == detect_classes_.end()) detect_classes_.push_back(a.spec.class_name);
  }
  region_classes_ = regionClassNames(scene);
}

ImageLabels FrameLabeler::label(const SonarFrame& frame, const Isometry3& X_MS) const {
  ImageLabels out;
  const PixelBoxes boxes = pixelBoxes(frame, scene_.assets.size(), spec_.min_visible_pixels);
  const std::vector<long>& pixels = boxes.pixels;
  out.assets.resize(scene_.assets.size());
  for (size_t j = 0; j < scene_.assets.size(); ++j) {
    const AssetModel& a = scene_.assets[j];
    AssetLabel& l = out.assets[j];
    l.asset = int(j);
    l.class_id = asset_class_[j];
    l.pixels = pixels[j];
    l.visible = pixels[j] >= spec_.min_visible_pixels;
    l.obb_pose = projectObb(X_MS, a.pose(), a.footprint_m, projection_);
    l.pose_box = clipBox(l.obb_pose, fan_, projection_.width, projection_.height, spec_.min_visible_fraction);
    if (l.visible) {
      out.any_visible = true;
      l.obb_pixels = boxes.obbs[j];
      if (l.obb_pixels) {
        l.pixel_box = clipBox(*l.obb_pixels, fan_, projection_.width, projection_.height, spec_.min_visible_fraction);
        if (!l.pose_box.polygon.empty() && !l.pixel_box->polygon.empty())
          l.iou = convexIou(l.pose_box.polygon, l.pixel_box->polygon);
        else
          l.iou = 0.0;
      }
      const ClippedBox* w = l.written(spec_.obb_source);
      l.status = w && w->kept ? LabelStatus::kWritten : LabelStatus::kClippedAway;
      if (l.status == LabelStatus::kWritten) ++out.objects;
    }
  }
  out.region_class = regionClassOfFrame(scene_, X_MS, pixels, spec_.min_visible_pixels, projection_.max_range);
  return out;
}

std::string FrameLabeler::yoloText(const ImageLabels& labels) const {
  std::string text;
  char line[256];
  for (const AssetLabel& l : labels.assets) {
    if (l.status != LabelStatus::kWritten) continue;
    const auto& c = l.written(spec_.obb_source)->corners;
    std::snprintf(line, sizeof line, "%d %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", l.class_id, c[0].x(), c[0].y(),
                  c[1].x(), c[1].y(), c[2].x(), c[2].y(), c[3].x(), c[3].y());
    text += line;
  }
  return text;
}

std::string FrameLabeler::dotaText(const ImageLabels& labels) const {
  std::string text;
  char line[512];
  for (const AssetLabel& l : labels.assets) {
    if (l.status != LabelStatus::kWritten) continue;
    const ClippedBox& b = *l.written(spec_.obb_source);
    std::string name = detect_classes_[size_t(l.class_id)];
    for (char& ch : name)
      if (ch == ' ' || ch == '\t') ch = '_';
    double p[8];
    for (size_t i = 0; i < 4; ++i)
      p[2 * i] = b.corners[i].x() * projection_.width, p[2 * i + 1] = b.corners[i].y() * projection_.height;
    std::snprintf(line, sizeof line, "%.2f %.2f %.2f %.2f %.2f %.2f %.2f %.2f %s %d\n", p[0], p[1], p[2], p[3], p[4],
                  p[5], p[6], p[7], name.c_str(), b.visible_fraction < 1.0 - 1e-9 ? 1 : 0);
    text += line;
  }
  return text;
}

}  // namespace flsim
