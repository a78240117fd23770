// Plotting: the PNG has the requested size, data lands where the axes say, equal aspect keeps
// squares square, bad series are rejected, output is deterministic.
#include "flsim/nav/plot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "flsim/nav/trajectory.h"
#include "flsim/util/error.h"
#include "flsim/util/image_io.h"
#include "nav_test_util.h"

namespace fs = std::filesystem;

namespace flsim {
namespace {

bool near(const cv::Vec3b& px, const Rgb& c, int tol) {
  return std::abs(px[0] - c.b) <= tol && std::abs(px[1] - c.g) <= tol && std::abs(px[2] - c.r) <= tol;
}

// Pixels of colour c (within tol) inside rect.
long countColour(const cv::Mat& img, const cv::Rect& rect, const Rgb& c, int tol = 10) {
  long n = 0;
  for (int y = rect.y; y < rect.y + rect.height; ++y)
    for (int x = rect.x; x < rect.x + rect.width; ++x) n += near(img.at<cv::Vec3b>(y, x), c, tol) ? 1 : 0;
  return n;
}

long countNonWhite(const cv::Mat& img, const cv::Rect& rect) {
  long n = 0;
  for (int y = rect.y; y < rect.y + rect.height; ++y)
    for (int x = rect.x; x < rect.x + rect.width; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      n += (p[0] < 200 || p[1] < 200 || p[2] < 200) ? 1 : 0;
    }
  return n;
}

Plot linePlot() {
  Plot p;
  p.title = "error vs distance";
  p.x_label = "distance travelled [m]";
  p.y_label = "position error [m]";
  LineSeries l;
  l.label = "mean";
  l.color = Rgb{200, 0, 0};
  for (int i = 0; i <= 100; ++i) {
    l.x.push_back(i);
    l.y.push_back(0.02 * i);
    l.band_low.push_back(0.02 * i - 0.3);
    l.band_high.push_back(0.02 * i + 0.3);
  }
  p.lines.push_back(l);
  ScatterSeries s;
  s.label = "samples";
  s.color = Rgb{0, 0, 200};
  s.x = {10, 50, 90};
  s.y = {1.5, 0.5, 1.0};
  p.scatters.push_back(s);
  return p;
}

TEST(Plot, WritesAPngOfTheRequestedSizeWithDataInThePlotArea) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("flsim_plot_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const auto& [w, h] : {std::pair{1000, 800}, std::pair{640, 480}}) {
    Plot p = linePlot();
    p.width_px = w, p.height_px = h;
    const fs::path file = dir / ("plot_" + std::to_string(w) + ".png");
    writePlotPng(file, p);
    const cv::Mat img = readImage(file);
    ASSERT_EQ(img.cols, w);
    ASSERT_EQ(img.rows, h);
    ASSERT_EQ(img.channels(), 3);
    // Line colour and band tint fill a good part of the central area.
    const cv::Rect centre(w / 4, h / 4, w / 2, h / 2);
    EXPECT_GT(countColour(img, centre, Rgb{200, 0, 0}, 30), w / 4);
    EXPECT_GT(countNonWhite(img, centre), w * h / 40);
    // Tick labels and axis labels put dark pixels in the left and bottom margins.
    EXPECT_GT(countNonWhite(img, cv::Rect(0, h / 4, w / 12, h / 2)), 50);
    EXPECT_GT(countNonWhite(img, cv::Rect(w / 4, h - h / 12, w / 2, h / 12)), 50);
  }
  fs::remove_all(dir);
}

TEST(Plot, DataLandsWhereTheAxesSay) {
  // One point at the centre of fixed ranges lands at the centre of the plot area; a point at
  // the top right of the range lands above and right of it.
  Plot p;
  p.x_range = std::make_pair(0.0, 10.0);
  p.y_range = std::make_pair(0.0, 10.0);
  p.legend = LegendPosition::kNone;
  ScatterSeries s;
  s.color = Rgb{0, 200, 0};
  s.size_px = 4;
  s.x = {5.0};
  s.y = {5.0};
  p.scatters.push_back(s);
  ScatterSeries t = s;
  t.color = Rgb{200, 0, 200};
  t.x = {9.0};
  t.y = {9.0};
  p.scatters.push_back(t);
  const cv::Mat img = renderPlot(p);
  cv::Point2d c_green(0, 0), c_magenta(0, 0);
  long ng = 0, nm = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b px = img.at<cv::Vec3b>(y, x);
      if (near(px, s.color, 5)) c_green += cv::Point2d(x, y), ++ng;
      if (near(px, t.color, 5)) c_magenta += cv::Point2d(x, y), ++nm;
    }
  ASSERT_GT(ng, 10);
  ASSERT_GT(nm, 10);
  c_green /= static_cast<double>(ng);
  c_magenta /= static_cast<double>(nm);
  // Layout of a 1000 x 800 plot without a title: the area spans x in [95, 970], y in [25, 730].
  EXPECT_NEAR(c_green.x, 95 + 0.5 * 875, 1.0);
  EXPECT_NEAR(c_green.y, 25 + 0.5 * 705, 1.0);
  EXPECT_NEAR(c_magenta.x, 95 + 0.9 * 875, 1.0);
  EXPECT_NEAR(c_magenta.y, 25 + 0.1 * 705, 1.0);
}

TEST(Plot, EqualAspectKeepsSquaresSquare) {
  Plot p;
  p.equal_aspect = true;
  p.width_px = 1000, p.height_px = 500;
  PolygonShape sq;
  sq.fill = Rgb{0, 0, 255};
  sq.edge = sq.fill;
  sq.fill_alpha = 1.0;
  sq.vertices = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  p.polygons.push_back(sq);
  LineSeries wide;  // makes the data range 4:1 so the y range must grow
  wide.x = {-40, 50};
  wide.y = {5, 5};
  wide.color = Rgb{255, 255, 254};
  p.lines.push_back(wide);
  const cv::Mat img = renderPlot(p);
  int x0 = img.cols, x1 = 0, y0 = img.rows, y1 = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      if (near(img.at<cv::Vec3b>(y, x), sq.fill, 5))
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  ASSERT_GT(x1 - x0, 20);
  EXPECT_NEAR(x1 - x0, y1 - y0, 2);
}

TEST(Plot, BestLegendCornerAvoidsTheData) {
  // A diagonal from bottom left to top right leaves the top-left corner free.
  Plot p;
  LineSeries l;
  l.label = "diagonal";
  l.width_px = 6;
  for (int i = 0; i <= 10; ++i) l.x.push_back(i), l.y.push_back(i);
  p.lines.push_back(l);
  const cv::Mat img = renderPlot(p);
  const Rgb border{150, 150, 150};
  EXPECT_GT(countColour(img, cv::Rect(95, 25, 437, 352), border, 2), 100);  // top-left quarter
  EXPECT_EQ(countColour(img, cv::Rect(533, 25, 437, 352), border, 2), 0);   // top-right quarter
}

TEST(Plot, IsDeterministic) {
  const cv::Mat a = renderPlot(linePlot()), b = renderPlot(linePlot());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(Plot, RejectsBadInput) {
  Plot p = linePlot();
  p.lines[0].y.pop_back();
  EXPECT_THROW(renderPlot(p), Error);
  p = linePlot();
  p.lines[0].band_low.pop_back();
  EXPECT_THROW(renderPlot(p), Error);
  p = linePlot();
  p.scatters[0].heading_rad = {1.0};
  EXPECT_THROW(renderPlot(p), Error);
  p = linePlot();
  p.width_px = 50;
  EXPECT_THROW(renderPlot(p), Error);
  p = linePlot();
  p.x_range = std::make_pair(1.0, 1.0);
  EXPECT_THROW(renderPlot(p), Error);
  // NaN points only break lines; an empty plot still renders.
  p = linePlot();
  p.lines[0].y[50] = std::nan("");
  EXPECT_NO_THROW(renderPlot(p));
  EXPECT_NO_THROW(renderPlot(Plot{}));
  EXPECT_THROW(writePlotPng("/nonexistent-dir/x.png", linePlot()), Error);
}

TEST(Plot, MapShowsFootprintsAndTrajectory) {
  const Scene scene = test::makeTestScene();
  const Trajectory t = generateTrajectory(test::makeTestMission(), scene);
  const std::vector<StampedPose> gt = toStampedPoses(t);
  const Plot p = trajectoryMapPlot(scene, gt, &gt, "map");
  EXPECT_TRUE(p.equal_aspect);
  ASSERT_EQ(p.polygons.size(), 2u);
  EXPECT_EQ(p.polygons[0].label, "box");
  // The box footprint is 4 x 2 rotated by 30 deg about (10, 5).
  const std::vector<Vector2> fp = assetFootprintPolygon(scene, 0);
  EXPECT_NEAR((fp[1] - fp[0]).norm(), 4.0, 1e-12);
  EXPECT_NEAR((fp[2] - fp[1]).norm(), 2.0, 1e-12);
  EXPECT_NEAR(std::atan2((fp[1] - fp[0]).y(), (fp[1] - fp[0]).x()), degToRad(30.0), 1e-12);
  EXPECT_NEAR(0.25 * (fp[0] + fp[1] + fp[2] + fp[3]).x(), 10.0, 1e-12);
  EXPECT_EQ(p.lines.size(), 2u);
  EXPECT_TRUE(p.lines[1].dashed);
  ASSERT_TRUE(p.x_range.has_value());
  const cv::Rect all(0, 0, 1000, 800);
  // Ground truth alone is drawn in palette colour 0; with dead reckoning on top (here the same
  // poses) the dashes cover part of it in colour 1.
  const cv::Mat truth_only = renderPlot(trajectoryMapPlot(scene, gt, nullptr, "map"));
  EXPECT_GT(countColour(truth_only, all, paletteColor(0), 20), 2000);
  EXPECT_EQ(countColour(truth_only, all, paletteColor(1), 20), 0);
  const cv::Mat both = renderPlot(p);
  EXPECT_GT(countColour(both, all, paletteColor(1), 20), 1000);
  // The footprints are filled grey (160 at opacity 0.6 over white = 198).
  EXPECT_GT(countColour(both, all, Rgb{198, 198, 198}, 4), 100);
}

}  // namespace
}  // namespace flsim
