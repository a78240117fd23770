#include "flsim/nav/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "flsim/scene/scene.h"
#include "flsim/util/error.h"
#include "flsim/util/image_io.h"

namespace flsim {
namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr double kSub = 1 << kShift;
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kAxis(40, 40, 40);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar bgr(const Rgb& c) {
  return cv::Scalar(c.b, c.g, c.r);
}

struct Range {
  double lo{std::numeric_limits<double>::infinity()};
  double hi{-std::numeric_limits<double>::infinity()};
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

// Data -> pixel transform of the plot area (pixel y grows downwards).
struct Transform {
  double x0, x1, y0, y1;  // data range
  cv::Rect area;          // plot area in the image
  double px(double x) const { return area.x + (x - x0) / (x1 - x0) * area.width; }
  double py(double y) const { return area.y + (y1 - y) / (y1 - y0) * area.height; }
  // Sub-pixel fixed-point point; clamped so far-away data cannot overflow OpenCV's ints.
  cv::Point fixed(double x, double y) const {
    const double lim = 1e5;
    return cv::Point(static_cast<int>(std::lround(std::clamp(px(x), -lim, lim) * kSub)),
                     static_cast<int>(std::lround(std::clamp(py(y), -lim, lim) * kSub)));
  }
};

// A 1-2-5 step giving about `target` intervals over `span`.
double niceStep(double span, double target) {
  const double raw = span / std::max(1.0, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw * (1.0 - 1e-9)) return m * mag;
  return 10.0 * mag;
}

std::string tickLabel(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(v) < step * 1e-6) v = 0.0;  // no "-0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void putTextCentered(cv::Mat& img, const std::string& text, cv::Point centre, double scale, int thickness,
                     const cv::Scalar& color, bool halo = false) {
  int baseline = 0;
  const cv::Size sz = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  const cv::Point org(centre.x - sz.width / 2, centre.y + sz.height / 2);
  if (halo) cv::putText(img, text, org, kFont, scale, kWhite, thickness + 3, cv::LINE_AA);
  cv::putText(img, text, org, kFont, scale, color, thickness, cv::LINE_AA);
}

// Blends `overlay` into `img` with opacity alpha where `mask` is set.
void blend(cv::Mat& img, const cv::Mat& overlay, const cv::Mat& mask, double alpha) {
  cv::Mat mixed;
  cv::addWeighted(overlay, alpha, img, 1.0 - alpha, 0.0, mixed);
  mixed.copyTo(img, mask);
}

// Runs of consecutive finite points of a series.
template <typename Fn>
void forEachRun(const std::vector<double>& x, const std::vector<double>& y, Fn fn) {
  size_t i = 0;
  while (i < x.size()) {
    while (i < x.size() && !(std::isfinite(x[i]) && std::isfinite(y[i]))) ++i;
    size_t j = i;
    while (j < x.size() && std::isfinite(x[j]) && std::isfinite(y[j])) ++j;
    if (j > i) fn(i, j);
    i = j;
  }
}

void drawDashed(cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& color, int width) {
  const double on = 10.0, off = 6.0;
  double phase = 0.0;  // position within the on+off period
  for (size_t k = 1; k < pts.size(); ++k) {
    const cv::Point2d a = pts[k - 1], b = pts[k];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    double s = 0.0;
    while (s < len) {
      const bool drawing = phase < on;
      const double step = std::min(len - s, drawing ? on - phase : on + off - phase);
      if (drawing) {
        const cv::Point2d p = a + (b - a) * (s / len), q = a + (b - a) * ((s + step) / len);
        cv::line(img, cv::Point(static_cast<int>(p.x * kSub), static_cast<int>(p.y * kSub)),
                 cv::Point(static_cast<int>(q.x * kSub), static_cast<int>(q.y * kSub)), color, width, cv::LINE_AA,
                 kShift);
      }
      s += step;
      phase = std::fmod(phase + step, on + off);
    }
  }
}

void checkSeries(const std::vector<double>& x, const std::vector<double>& y, const std::string& what) {
  require(x.size() == y.size(),
          "plot: " + what + ": x has " + std::to_string(x.size()) + " values but y has " + std::to_string(y.size()));
}

}  // namespace

Rgb paletteColor(size_t index) {
  // Okabe & Ito (2008), without black and yellow (too light on white).
  static const Rgb kPalette[] = {{0, 114, 178},   {213, 94, 0},   {0, 158, 115},
                                 {204, 121, 167}, {86, 180, 233}, {230, 159, 0}};
  return kPalette[index % (sizeof kPalette / sizeof kPalette[0])];
}

cv::Mat renderPlot(const Plot& plot) {
  require(plot.width_px >= 200 && plot.width_px <= 10000 && plot.height_px >= 150 && plot.height_px <= 10000,
          "plot: size must be within 200x150 .. 10000x10000 px, got " + std::to_string(plot.width_px) + "x" +
              std::to_string(plot.height_px));
  for (const LineSeries& l : plot.lines) {
    checkSeries(l.x, l.y, "line '" + l.label + "'");
    require((l.band_low.empty() && l.band_high.empty()) ||
                (l.band_low.size() == l.x.size() && l.band_high.size() == l.x.size()),
            "plot: line '" + l.label + "': band_low and band_high must both be empty or have one value per point");
  }
  for (const ScatterSeries& s : plot.scatters) {
    checkSeries(s.x, s.y, "scatter '" + s.label + "'");
    require(s.heading_rad.empty() || s.heading_rad.size() == s.x.size(),
            "plot: scatter '" + s.label + "': heading_rad must be empty or have one value per point");
  }

  // ---- data ranges
  Range rx, ry;
  for (const PolygonShape& p : plot.polygons)
    for (const Vector2& v : p.vertices) rx.add(v.x()), ry.add(v.y());
  for (const LineSeries& l : plot.lines)
    for (size_t i = 0; i < l.x.size(); ++i) {
      rx.add(l.x[i]), ry.add(l.y[i]);
      if (!l.band_low.empty()) ry.add(l.band_low[i]), ry.add(l.band_high[i]);
    }
  for (const ScatterSeries& s : plot.scatters)
    for (size_t i = 0; i < s.x.size(); ++i) rx.add(s.x[i]), ry.add(s.y[i]);
  for (const TextAnnotation& t : plot.texts) rx.add(t.x), ry.add(t.y);
  auto finalize = [](Range r, const std::optional<std::pair<double, double>>& fixed, const char* axis) {
    if (fixed) {
      require(std::isfinite(fixed->first) && std::isfinite(fixed->second) && fixed->first < fixed->second,
              std::string("plot: ") + axis + "_range must be finite with min < max");
      return std::make_pair(fixed->first, fixed->second);
    }
    if (!r.valid()) return std::make_pair(0.0, 1.0);
    double span = r.hi - r.lo;
    if (span <= 0.0) span = std::max(1.0, std::abs(r.lo) * 0.2);
    const double mid = 0.5 * (r.lo + r.hi);
    return std::make_pair(mid - 0.55 * span, mid + 0.55 * span);
  };
  auto [x0, x1] = finalize(rx, plot.x_range, "x");
  auto [y0, y1] = finalize(ry, plot.y_range, "y");

  // ---- layout: title on top, tick labels and axis labels left and below
  const double ui = std::clamp(std::min(plot.width_px / 1000.0, plot.height_px / 800.0), 0.6, 2.0);
  const double tick_scale = 0.5 * ui, label_scale = 0.6 * ui, title_scale = 0.75 * ui;
  const int thin = 1, bold = std::max(1, static_cast<int>(std::lround(2 * ui)));
  const int left = static_cast<int>(95 * ui), right = static_cast<int>(30 * ui);
  const int top = static_cast<int>((plot.title.empty() ? 25 : 55) * ui), bottom = static_cast<int>(70 * ui);
  cv::Rect area(left, top, plot.width_px - left - right, plot.height_px - top - bottom);
  if (plot.equal_aspect) {
    // Grow the tighter axis' range so one data unit spans the same pixels on both axes.
    const double sx = area.width / (x1 - x0), sy = area.height / (y1 - y0);
    if (sx > sy) {
      const double half = 0.5 * area.width / sy, mid = 0.5 * (x0 + x1);
      x0 = mid - half, x1 = mid + half;
    } else {
      const double half = 0.5 * area.height / sx, mid = 0.5 * (y0 + y1);
      y0 = mid - half, y1 = mid + half;
    }
  }
  const Transform T{x0, x1, y0, y1, area};

  cv::Mat img(plot.height_px, plot.width_px, CV_8UC3, kWhite);

  // ---- ticks and grid
  const double xstep = niceStep(x1 - x0, area.width / (110.0 * ui));
  const double ystep = niceStep(y1 - y0, area.height / (70.0 * ui));
  std::vector<double> xticks, yticks;
  for (double v = std::ceil(x0 / xstep - 1e-9) * xstep; v <= x1 + 1e-9 * xstep; v += xstep) xticks.push_back(v);
  for (double v = std::ceil(y0 / ystep - 1e-9) * ystep; v <= y1 + 1e-9 * ystep; v += ystep) yticks.push_back(v);
  if (plot.grid) {
    for (double v : xticks) {
      const int x = static_cast<int>(std::lround(T.px(v)));
      cv::line(img, {x, area.y}, {x, area.y + area.height}, kGrid, thin);
    }
    for (double v : yticks) {
      const int y = static_cast<int>(std::lround(T.py(v)));
      cv::line(img, {area.x, y}, {area.x + area.width, y}, kGrid, thin);
    }
  }

  // ---- data, clipped to the plot area: draw into a canvas, copy its area back
  cv::Mat canvas = img.clone();
  const cv::Mat none;
  for (const PolygonShape& poly : plot.polygons) {
    if (poly.vertices.size() < 3) continue;
    std::vector<cv::Point> pts;
    for (const Vector2& v : poly.vertices) pts.push_back(T.fixed(v.x(), v.y()));
    cv::Mat overlay = canvas.clone(), mask(canvas.size(), CV_8U, cv::Scalar(0));
    cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{pts}, bgr(poly.fill), cv::LINE_AA, kShift);
    cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255), cv::LINE_8, kShift);
    blend(canvas, overlay, mask, std::clamp(poly.fill_alpha, 0.0, 1.0));
    cv::polylines(canvas, pts, true, bgr(poly.edge), bold, cv::LINE_AA, kShift);
  }
  for (const LineSeries& l : plot.lines) {
    if (l.band_low.empty()) continue;
    cv::Mat overlay = canvas.clone(), mask(canvas.size(), CV_8U, cv::Scalar(0));
    std::vector<double> lo_ok(l.x.size());
    for (size_t i = 0; i < l.x.size(); ++i)
      lo_ok[i] = std::isfinite(l.band_low[i]) && std::isfinite(l.band_high[i]) ? l.y[i] : NAN;
    forEachRun(l.x, lo_ok, [&](size_t i, size_t j) {
      std::vector<cv::Point> pts;
      for (size_t k = i; k < j; ++k) pts.push_back(T.fixed(l.x[k], l.band_high[k]));
      for (size_t k = j; k-- > i;) pts.push_back(T.fixed(l.x[k], l.band_low[k]));
      cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{pts}, bgr(l.color), cv::LINE_AA, kShift);
      cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255), cv::LINE_8, kShift);
    });
    blend(canvas, overlay, mask, std::clamp(l.band_alpha, 0.0, 1.0));
  }
  for (const LineSeries& l : plot.lines) {
    const int w = std::max(1, static_cast<int>(std::lround(l.width_px)));
    forEachRun(l.x, l.y, [&](size_t i, size_t j) {
      if (l.dashed) {
        std::vector<cv::Point2d> pts;
        for (size_t k = i; k < j; ++k) pts.emplace_back(T.px(l.x[k]), T.py(l.y[k]));
        drawDashed(canvas, pts, bgr(l.color), w);
      } else if (j - i == 1) {
        cv::circle(canvas, T.fixed(l.x[i], l.y[i]), w * static_cast<int>(kSub), bgr(l.color), cv::FILLED, cv::LINE_AA,
                   kShift);
      } else {
        std::vector<cv::Point> pts;
        for (size_t k = i; k < j; ++k) pts.push_back(T.fixed(l.x[k], l.y[k]));
        cv::polylines(canvas, pts, false, bgr(l.color), w, cv::LINE_AA, kShift);
      }
    });
  }
  for (const ScatterSeries& s : plot.scatters) {
    const double alpha = std::clamp(s.alpha, 0.0, 1.0);
    cv::Mat target = alpha < 1.0 ? canvas.clone() : canvas;
    const int r = std::max(1, static_cast<int>(std::lround(s.size_px * kSub)));
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (s.heading_rad.empty()) {
        cv::circle(target, T.fixed(s.x[i], s.y[i]), r, bgr(s.color), cv::FILLED, cv::LINE_AA, kShift);
        continue;
      }
      // Arrow of 3 * size_px pixels along the heading as seen on the plot.
      const double h = s.heading_rad[i], eps = 1e-3 * (x1 - x0);
      const double dx = T.px(s.x[i] + eps * std::cos(h)) - T.px(s.x[i]);
      const double dy = T.py(s.y[i] + eps * std::sin(h)) - T.py(s.y[i]);
      const double n = std::hypot(dx, dy), len = 3.0 * s.size_px + 6.0;
      if (!(n > 0.0)) continue;
      const cv::Point2d a(T.px(s.x[i]), T.py(s.y[i])), b = a + cv::Point2d(dx, dy) * (len / n);
      cv::arrowedLine(target, cv::Point(static_cast<int>(a.x * kSub), static_cast<int>(a.y * kSub)),
                      cv::Point(static_cast<int>(b.x * kSub), static_cast<int>(b.y * kSub)), bgr(s.color),
                      std::max(1, static_cast<int>(std::lround(s.size_px / 2))), cv::LINE_AA, kShift, 0.35);
    }
    if (alpha < 1.0) cv::addWeighted(target, alpha, canvas, 1.0 - alpha, 0.0, canvas);
  }
  for (const PolygonShape& poly : plot.polygons) {
    if (poly.label.empty() || poly.vertices.empty()) continue;
    Vector2 c(0.0, 0.0);
    for (const Vector2& v : poly.vertices) c += v;
    c /= static_cast<double>(poly.vertices.size());
    putTextCentered(canvas, poly.label, {static_cast<int>(T.px(c.x())), static_cast<int>(T.py(c.y()))}, tick_scale,
                    thin, kBlack, true);
  }
  for (const TextAnnotation& t : plot.texts) {
    int baseline = 0;
    const cv::Size sz = cv::getTextSize(t.text, kFont, tick_scale, thin, &baseline);
    const cv::Point org(static_cast<int>(T.px(t.x)), static_cast<int>(T.py(t.y)) + sz.height / 2);
    cv::putText(canvas, t.text, org, kFont, tick_scale, kWhite, thin + 3, cv::LINE_AA);
    cv::putText(canvas, t.text, org, kFont, tick_scale, bgr(t.color), thin, cv::LINE_AA);
  }
  canvas(area).copyTo(img(area));

  // ---- frame, ticks, tick labels
  cv::rectangle(img, area, kAxis, thin);
  const int tick_len = static_cast<int>(6 * ui);
  for (double v : xticks) {
    const int x = static_cast<int>(std::lround(T.px(v)));
    cv::line(img, {x, area.y + area.height}, {x, area.y + area.height + tick_len}, kAxis, thin);
    putTextCentered(img, tickLabel(v, xstep), {x, area.y + area.height + tick_len + static_cast<int>(12 * ui)},
                    tick_scale, thin, kAxis);
  }
  int widest = 0;
  for (double v : yticks) {
    const int y = static_cast<int>(std::lround(T.py(v)));
    cv::line(img, {area.x - tick_len, y}, {area.x, y}, kAxis, thin);
    const std::string label = tickLabel(v, ystep);
    int baseline = 0;
    const cv::Size sz = cv::getTextSize(label, kFont, tick_scale, thin, &baseline);
    widest = std::max(widest, sz.width);
    cv::putText(img, label, {area.x - tick_len - 4 - sz.width, y + sz.height / 2}, kFont, tick_scale, kAxis, thin,
                cv::LINE_AA);
  }

  // ---- axis labels and title
  if (!plot.x_label.empty())
    putTextCentered(img, plot.x_label, {area.x + area.width / 2, plot.height_px - static_cast<int>(22 * ui)},
                    label_scale, thin, kBlack);
  if (!plot.y_label.empty()) {
    int baseline = 0;
    const cv::Size sz = cv::getTextSize(plot.y_label, kFont, label_scale, thin, &baseline);
    cv::Mat strip(sz.height + baseline + 6, sz.width + 6, CV_8UC3, kWhite);
    cv::putText(strip, plot.y_label, {3, sz.height + 3}, kFont, label_scale, kBlack, thin, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x = std::max(0, area.x - tick_len - 10 - widest - rotated.cols);
    const int y = std::clamp(area.y + area.height / 2 - rotated.rows / 2, 0, plot.height_px - rotated.rows);
    if (rotated.rows <= plot.height_px && x + rotated.cols <= plot.width_px)
      rotated.copyTo(img(cv::Rect(x, y, rotated.cols, rotated.rows)));
  }
  if (!plot.title.empty())
    putTextCentered(img, plot.title, {plot.width_px / 2, static_cast<int>(26 * ui)}, title_scale, bold, kBlack);

  // ---- legend
  struct Entry {
    std::string label;
    const LineSeries* line;
    const ScatterSeries* scatter;
  };
  std::vector<Entry> entries;
  for (const LineSeries& l : plot.lines)
    if (!l.label.empty()) entries.push_back({l.label, &l, nullptr});
  for (const ScatterSeries& s : plot.scatters)
    if (!s.label.empty()) entries.push_back({s.label, nullptr, &s});
  if (!entries.empty() && plot.legend != LegendPosition::kNone) {
    const int row = static_cast<int>(24 * ui), swatch = static_cast<int>(34 * ui), pad = static_cast<int>(10 * ui);
    int text_w = 0;
    for (const Entry& e : entries) {
      int baseline = 0;
      text_w = std::max(text_w, cv::getTextSize(e.label, kFont, tick_scale, thin, &baseline).width);
    }
    const int w = pad + swatch + pad + text_w + pad, h = pad + row * static_cast<int>(entries.size()) + pad / 2;
    auto corner = [&](LegendPosition where) {
      const bool on_right = where == LegendPosition::kTopRight || where == LegendPosition::kBottomRight;
      const bool on_top = where == LegendPosition::kTopRight || where == LegendPosition::kTopLeft;
      return cv::Point(on_right ? area.x + area.width - w - pad : area.x + pad,
                       on_top ? area.y + pad : area.y + area.height - h - pad);
    };
    LegendPosition pos = plot.legend;
    if (pos == LegendPosition::kBest) {
      // The corner whose box hides the fewest data pixels (darker than the grid).
      long best = -1;
      for (LegendPosition c : {LegendPosition::kTopRight, LegendPosition::kTopLeft, LegendPosition::kBottomRight,
                               LegendPosition::kBottomLeft}) {
        const cv::Rect r = cv::Rect(corner(c), cv::Size(w, h)) & area;
        long covered = 0;
        for (int y = r.y; y < r.y + r.height; ++y) {
          const cv::Vec3b* row_px = canvas.ptr<cv::Vec3b>(y);
          for (int x = r.x; x < r.x + r.width; ++x)
            covered += (row_px[x][0] < 200 || row_px[x][1] < 200 || row_px[x][2] < 200) ? 1 : 0;
        }
        if (best < 0 || covered < best) best = covered, pos = c;
      }
    }
    const int bx = corner(pos).x, by = corner(pos).y;
    cv::Rect box = cv::Rect(bx, by, w, h) & cv::Rect(0, 0, plot.width_px, plot.height_px);
    cv::Mat roi = img(box);
    cv::Mat white(roi.size(), roi.type(), kWhite);
    cv::addWeighted(white, 0.88, roi, 0.12, 0.0, roi);
    cv::rectangle(img, box, cv::Scalar(150, 150, 150), thin);
    for (size_t i = 0; i < entries.size(); ++i) {
      const int cy = by + pad + row * static_cast<int>(i) + row / 2;
      const int sx0 = bx + pad, sx1 = bx + pad + swatch;
      if (const LineSeries* l = entries[i].line) {
        if (!l->band_low.empty()) {
          cv::Mat band = img(cv::Rect(sx0, cy - row / 3, swatch, 2 * (row / 3)));
          cv::Mat fill(band.size(), band.type(), bgr(l->color));
          cv::addWeighted(fill, std::clamp(l->band_alpha, 0.0, 1.0), band, 1.0 - std::clamp(l->band_alpha, 0.0, 1.0),
                          0.0, band);
        }
        const int lw = std::max(1, static_cast<int>(std::lround(l->width_px)));
        if (l->dashed)
          drawDashed(img, {cv::Point2d(sx0, cy), cv::Point2d(sx1, cy)}, bgr(l->color), lw);
        else
          cv::line(img, {sx0, cy}, {sx1, cy}, bgr(l->color), lw, cv::LINE_AA);
      } else if (const ScatterSeries* s = entries[i].scatter) {
        if (s->heading_rad.empty())
          cv::circle(img, {(sx0 + sx1) / 2, cy}, std::max(2, static_cast<int>(std::lround(s->size_px + 1))),
                     bgr(s->color), cv::FILLED, cv::LINE_AA);
        else
          cv::arrowedLine(img, {sx0 + 4, cy}, {sx1 - 4, cy}, bgr(s->color),
                          std::max(1, static_cast<int>(std::lround(s->size_px / 2))), cv::LINE_AA, 0, 0.35);
      }
      int baseline = 0;
      const cv::Size sz = cv::getTextSize(entries[i].label, kFont, tick_scale, thin, &baseline);
      cv::putText(img, entries[i].label, {sx1 + pad, cy + sz.height / 2}, kFont, tick_scale, kBlack, thin, cv::LINE_AA);
    }
  }
  return img;
}

void writePlotPng(const std::filesystem::path& path, const Plot& plot) {
  writePng(path, renderPlot(plot), PngOptions{6, false});
}

std::vector<Vector2> assetFootprintPolygon(const Scene& scene, size_t index) {
  require(index < scene.assets.size(), "assetFootprintPolygon: asset index " + std::to_string(index) +
                                           " out of range (" + std::to_string(scene.assets.size()) + " assets)");
  const AssetModel& a = scene.assets[index];
  const double hx = 0.5 * a.footprint_m.x(), hy = 0.5 * a.footprint_m.y();
  const double c = std::cos(a.spec.pose.yaw), s = std::sin(a.spec.pose.yaw);
  std::vector<Vector2> out;
  for (const Vector2& q : {Vector2(-hx, -hy), Vector2(hx, -hy), Vector2(hx, hy), Vector2(-hx, hy)})
    out.emplace_back(a.spec.pose.x + c * q.x() - s * q.y(), a.spec.pose.y + s * q.x() + c * q.y());
  return out;
}

void addAssetFootprints(Plot& plot, const Scene& scene) {
  for (size_t i = 0; i < scene.assets.size(); ++i) {
    PolygonShape p;
    p.label = scene.assets[i].spec.name;
    p.vertices = assetFootprintPolygon(scene, i);
    plot.polygons.push_back(std::move(p));
  }
}

LineSeries poseLine(const std::vector<StampedPose>& poses, const std::string& label, Rgb color, double width_px) {
  LineSeries l;
  l.label = label;
  l.color = color;
  l.width_px = width_px;
  l.x.reserve(poses.size());
  l.y.reserve(poses.size());
  for (const StampedPose& p : poses) l.x.push_back(p.pose.x), l.y.push_back(p.pose.y);
  return l;
}

Plot trajectoryMapPlot(const Scene& scene, const std::vector<StampedPose>& truth,
                       const std::vector<StampedPose>* dead_reckoning, const std::string& title, double arrow_spacing_m,
                       double margin_m) {
  Plot plot;
  plot.title = title;
  plot.x_label = "x [m]";
  plot.y_label = "y [m]";
  plot.equal_aspect = true;
  addAssetFootprints(plot, scene);
  plot.lines.push_back(poseLine(truth, "ground truth", paletteColor(0), 2.0));
  if (dead_reckoning) {
    LineSeries dr = poseLine(*dead_reckoning, "dead reckoning", paletteColor(1), 2.0);
    dr.dashed = true;
    plot.lines.push_back(std::move(dr));
  }
  ScatterSeries arrows;
  arrows.label = "heading (every " + tickLabel(arrow_spacing_m, 1.0) + " m)";
  arrows.color = Rgb{0, 60, 110};
  arrows.size_px = 4.0;
  double next = 0.0, travelled = 0.0;
  Range rx, ry;
  for (size_t i = 0; i < truth.size(); ++i) {
    const Pose2& p = truth[i].pose;
    if (i > 0) travelled += std::hypot(p.x - truth[i - 1].pose.x, p.y - truth[i - 1].pose.y);
    if (travelled >= next) {
      arrows.x.push_back(p.x), arrows.y.push_back(p.y), arrows.heading_rad.push_back(p.yaw);
      next += arrow_spacing_m;
    }
    rx.add(p.x), ry.add(p.y);
  }
  plot.scatters.push_back(std::move(arrows));
  if (!truth.empty()) {
    ScatterSeries start;
    start.label = "start";
    start.color = Rgb{0, 158, 115};
    start.size_px = 6.0;
    start.x = {truth.front().pose.x};
    start.y = {truth.front().pose.y};
    plot.scatters.push_back(std::move(start));
    plot.x_range = std::make_pair(rx.lo - margin_m, rx.hi + margin_m);
    plot.y_range = std::make_pair(ry.lo - margin_m, ry.hi + margin_m);
  }
  return plot;
}

}  // namespace flsim
