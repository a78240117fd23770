#include "flsim/dataset/preview.h"

#include <opencv2/imgproc.hpp>

#include <string>
#include <vector>

namespace flsim {
namespace {

const cv::Scalar kWritten(60, 230, 60);  // green (BGR)
const cv::Scalar kOther(0, 165, 255);    // orange
const cv::Scalar kClipped(60, 60, 235);  // red
const cv::Scalar kText(240, 240, 240);

std::vector<cv::Point> cornersOf(const nlohmann::json& corners, int scale, int top) {
  std::vector<cv::Point> pts;
  for (const auto& c : corners)
    pts.emplace_back(int(std::lround(c[0].get<double>() * scale)), top + int(std::lround(c[1].get<double>() * scale)));
  return pts;
}

void label(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& colour, double size = 0.5) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, size, 1, &base);
  at.x = std::clamp(at.x, 2, std::max(2, img.cols - sz.width - 2));
  at.y = std::clamp(at.y, sz.height + 2, img.rows - base - 2);
  cv::rectangle(img, cv::Point(at.x - 2, at.y - sz.height - 2), cv::Point(at.x + sz.width + 2, at.y + base + 1),
                cv::Scalar(20, 20, 20), cv::FILLED);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, size, colour, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat drawLabelPreview(const cv::Mat& fan, const nlohmann::json& meta, ObbSource written, int scale,
                         double max_range_m) {
  const int header = 58, footer = 30;
  cv::Mat big;
  cv::resize(fan, big, cv::Size(), scale, scale, cv::INTER_NEAREST);
  cv::Mat bgr;
  cv::cvtColor(big, bgr, cv::COLOR_GRAY2BGR);
  cv::Mat canvas(bgr.rows + header + footer, bgr.cols, CV_8UC3, cv::Scalar(30, 30, 30));
  bgr.copyTo(canvas(cv::Rect(0, header, bgr.cols, bgr.rows)));

  // Range ticks along the boresight (v = H (1 - R / R_max) in the fan): the image's scale.
  if (max_range_m > 0.0) {
    const double step = max_range_m > 30.0 ? 10.0 : 5.0;
    for (double r = step; r <= max_range_m + 1e-9; r += step) {
      const int v = header + int(std::lround(bgr.rows * (1.0 - r / max_range_m)));
      const int u = bgr.cols / 2;
      cv::line(canvas, cv::Point(u - 6, v), cv::Point(u + 6, v), kText, 1);
      char t[32];
      std::snprintf(t, sizeof t, "%g m", r);
      label(canvas, t, cv::Point(u + 9, v + 5), kText, 0.4);
    }
  }

  const char* written_key = written == ObbSource::kPose ? "box_pose" : "box_pixels";
  const char* other_key = written == ObbSource::kPose ? "box_pixels" : "box_pose";
  for (const auto& a : meta.at("assets")) {
    if (!a.at("visible").get<bool>()) continue;
    const std::string status = a.at("status").get<std::string>();
    const auto& w = a.at(written_key);
    const auto& o = a.at(other_key);
    if (!o.is_null() && o.at("kept").get<bool>()) {
      const auto pts = cornersOf(o.at("corners_px"), scale, header);
      cv::polylines(canvas, pts, true, kOther, 1, cv::LINE_AA);
    }
    if (w.is_null() || !w.contains("corners_px")) continue;
    const auto pts = cornersOf(w.at("corners_px"), scale, header);
    const bool ok = status == "written";
    cv::polylines(canvas, pts, true, ok ? kWritten : kClipped, ok ? 3 : 1, cv::LINE_AA);
    cv::Point top = pts[0];
    for (const auto& p : pts)
      if (p.y < top.y) top = p;
    char text[160];
    std::snprintf(text, sizeof text, "%s%s %ld px", a.at("class").get<std::string>().c_str(), ok ? "" : " (clipped)",
                  a.at("pixels").get<long>());
    label(canvas, text, cv::Point(top.x - 30, top.y - 8), ok ? kWritten : kClipped);
  }

  char line[256];
  std::snprintf(line, sizeof line, "%s   [%s]", meta.at("name").get<std::string>().c_str(),
                meta.at("split").get<std::string>().c_str());
  label(canvas, line, cv::Point(6, 20), kText);
  std::snprintf(line, sizeof line, "region class %d: %s   objects: %d", meta.at("region_class").get<int>(),
                meta.at("region_name").get<std::string>().c_str(), meta.at("objects").get<int>());
  label(canvas, line, cv::Point(6, 44), kText);
  const int y = canvas.rows - 10;
  cv::line(canvas, cv::Point(8, y - 5), cv::Point(36, y - 5), kWritten, 3);
  std::snprintf(line, sizeof line, "label (OBB from %s)", obbSourceName(written));
  label(canvas, line, cv::Point(42, y), kText, 0.45);
  cv::line(canvas, cv::Point(250, y - 5), cv::Point(278, y - 5), kOther, 1);
  std::snprintf(line, sizeof line, "OBB from %s", written == ObbSource::kPose ? "pixels" : "pose");
  label(canvas, line, cv::Point(284, y), kText, 0.45);
  cv::line(canvas, cv::Point(430, y - 5), cv::Point(458, y - 5), kClipped, 1);
  label(canvas, "clipped away", cv::Point(464, y), kText, 0.45);
  return canvas;
}

}  // namespace flsim
