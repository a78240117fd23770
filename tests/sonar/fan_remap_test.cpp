// The fan gather against its definition, computed here from the projection model alone: on
// random polar data, every pixel's display value is the bilinear blend of its four cells, and
// its ground truth the strongest echoing cell whose centre falls in it, else its nearest cell.
#include "flsim/sonar/fan_remap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "flsim/util/error.h"

namespace flsim {
namespace {

struct Case {
  SonarConfig config;
  std::vector<int> sector_begin;
  // The frame says which bins of each beam are empty (as the renderer does): beam b has echo
  // only in bins [lo_b, hi_b), drawn at random (some beams have none), and no id or range
  // outside them.
  bool echo_extents = false;
};

// Sizes the frame (`f` with its range maps, as a render that asks for them).
void sizeFrame(SonarFrame& f, int beams, int bins, int width, int height) {
  f.resize(beams, bins, width, height);
  f.with_ranges = true;
  f.polar_range.assign(f.polar.size(), 0.0f);
  f.fan_range.assign(f.fan.size(), 0.0f);
}

// Fills the polar arrays with random values: ids 0 (no echo) in about a third of the cells.
void randomPolar(SonarFrame& f, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255), id(0, 5);
  std::uniform_real_distribution<float> strength(0.0f, 1.0f), range(0.0f, 30.0f);
  for (size_t i = 0; i < f.polar.size(); ++i) {
    f.polar_u8[i] = uint8_t(byte(rng));
    f.polar[i] = strength(rng);
    const int v = id(rng);
    f.polar_instance[i] = uint16_t(v < 2 ? 0 : v);
    f.polar_range[i] = range(rng);
  }
}

void expectGatherMatchesDefinition(const Case& c) {
  const SonarConfig& config = c.config;
  const ProjectionModel model(config);
  const std::vector<double> bearings = config.bearings();
  const int beams = config.num_beams, bins = config.numRangeBins(), W = config.image_width_px,
            H = config.image_height_px;
  const double bin_m = config.range_resolution_m;
  const FanRemap remap(model, bearings, bins, bin_m, c.sector_begin);
  SonarFrame f;
  sizeFrame(f, beams, bins, W, H);
  randomPolar(f, 7);
  long empty_cells = 0;
  if (c.echo_extents) {
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> bin(0, bins), none(0, 9);
    f.echo_lo.assign(size_t(beams), 0);
    f.echo_hi.assign(size_t(beams), 0);
    for (int b = 0; b < beams; ++b) {
      int lo = bin(rng), hi = bin(rng);
      if (lo > hi) std::swap(lo, hi);
      if (none(rng) == 0) lo = bins, hi = 0;
      if (none(rng) < 3) hi = bins;  // echo to the end of the beam, as a seabed gives
      f.echo_lo[size_t(b)] = lo, f.echo_hi[size_t(b)] = hi;
      for (int k = 0; k < bins; ++k)
        if (k < lo || k >= hi) {
          const size_t i = size_t(b) * bins + size_t(k);
          f.polar_instance[i] = 0, f.polar_range[i] = 0.0f;
          ++empty_cells;
        }
    }
  }
  std::fill(f.fan.begin(), f.fan.end(), uint8_t(0xab));  // stale values every pixel must overwrite
  std::fill(f.fan_instance.begin(), f.fan_instance.end(), uint16_t(0xabcd));
  std::fill(f.fan_range.begin(), f.fan_range.end(), -7.0f);
  // The same polar data, gathered without the ranges (as a render that does not ask for them).
  SonarFrame no_ranges = f;
  no_ranges.with_ranges = false;
  no_ranges.polar_range.clear();
  no_ranges.fan_range.clear();
  ASSERT_EQ(remap.sectors(), int(c.sector_begin.size()) - 1);
  for (int s = remap.sectors() - 1; s >= 0; --s) remap.gather(f, s);  // any order
  for (int s = 0; s < remap.sectors(); ++s) remap.gather(no_ranges, s);
  EXPECT_EQ(no_ranges.fan, f.fan);
  EXPECT_EQ(no_ranges.fan_instance, f.fan_instance);
  EXPECT_TRUE(no_ranges.fan_range.empty());
  // Asking for the ranges of a frame whose arrays were not sized for them is an error, not a
  // read or write past their end.
  no_ranges.with_ranges = true;
  EXPECT_THROW(remap.gather(no_ranges, 0), Error);
  no_ranges.fan_range.assign(no_ranges.fan.size(), 0.0f);
  EXPECT_THROW(remap.gather(no_ranges, 0), Error);

  // Cells by the pixel holding their centre.
  std::map<int, std::vector<int>> centred;
  for (int b = 0; b < beams; ++b)
    for (int k = 0; k < bins; ++k) {
      const double r = (k + 0.5) * bin_m;
      if (!inFan(model, r, bearings[size_t(b)])) continue;
      const Vector2 uv = polarToPixel(model, r, bearings[size_t(b)]);
      const int u = int(std::floor(uv.x())), v = int(std::floor(uv.y()));
      if (u >= 0 && v >= 0 && u < W && v < H) centred[v * W + u].push_back(b * bins + k);
    }
  long inside = 0, contested = 0;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const int p = v * W + u;
      const Spherical s = pixelToPolar(model, Vector2(u + 0.5, v + 0.5));
      if (!inFan(model, s.range, s.azimuth)) {
        ASSERT_EQ(f.fan[size_t(p)], 0) << u << "," << v;
        ASSERT_EQ(f.fan_instance[size_t(p)], 0) << u << "," << v;
        ASSERT_EQ(f.fan_range[size_t(p)], 0.0f) << u << "," << v;
        continue;
      }
      ++inside;
      // Bracketing beams and bins, and the blend weights.
      const int hi = int(std::upper_bound(bearings.begin(), bearings.end(), s.azimuth) - bearings.begin());
      const int b0 = std::clamp(hi - 1, 0, beams - 1), b1 = std::min(b0 + 1, beams - 1);
      const double fb = hi <= 0 || hi >= beams
                            ? 0.0
                            : (s.azimuth - bearings[size_t(b0)]) / (bearings[size_t(b1)] - bearings[size_t(b0)]);
      const double fk_all = std::clamp(s.range / bin_m - 0.5, 0.0, double(bins - 1));
      const int k0 = int(fk_all), k1 = std::min(k0 + 1, bins - 1);
      const double fk = fk_all - k0;
      const auto at = [&](int b, int k) { return double(f.polar_u8[size_t(b) * bins + size_t(k)]); };
      const double blend =
          (1 - fb) * ((1 - fk) * at(b0, k0) + fk * at(b0, k1)) + fb * ((1 - fk) * at(b1, k0) + fk * at(b1, k1));
      // Weights in 1/256 (each off by at most 1/512 of a 255 step) and the final rounding.
      ASSERT_NEAR(f.fan[size_t(p)], blend, 1.5) << u << "," << v;

      int best = (fb >= 0.5 ? b1 : b0) * bins + std::clamp(int(std::floor(s.range / bin_m)), 0, bins - 1);
      float best_strength = -1.0f;
      const auto it = centred.find(p);
      if (it != centred.end()) {
        contested += it->second.size() > 1;
        for (const int cell : it->second)
          if (f.polar_instance[size_t(cell)] != 0 && f.polar[size_t(cell)] > best_strength)
            best = cell, best_strength = f.polar[size_t(cell)];
      }
      ASSERT_EQ(f.fan_instance[size_t(p)], f.polar_instance[size_t(best)]) << u << "," << v;
      ASSERT_EQ(f.fan_range[size_t(p)], f.polar_range[size_t(best)]) << u << "," << v;
    }
  EXPECT_EQ(size_t(inside), remap.coveredPixels());
  if (c.echo_extents) {
    EXPECT_GT(empty_cells, long(f.polar.size()) / 4);  // the case skips cells
  }
  EXPECT_GT(contested, inside / 10);  // the case exercises pixels with several cells
}

// The contest key orders cells as the definition does: any echo above none, then by strength,
// equal strengths equal (so the first of them keeps the pixel).
TEST(FanRemap, ContestKeysOrderCellsAsTheirStrengths) {
  EXPECT_EQ(contestKey(kNoEcho, 5.0f), 0u);
  EXPECT_GT(contestKey(kSeabedInstance, 0.0f), 0u);
  EXPECT_EQ(contestKey(kSeabedInstance, 0.25f), contestKey(assetInstance(3), 0.25f));
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> strength(0.0f, 1.0f);
  std::uniform_real_distribution<double> exponent(-40.0, 30.0);
  for (int i = 0; i < 100000; ++i) {
    const float a = i % 2 ? strength(rng) : float(std::pow(10.0, exponent(rng)));
    const float b = i % 3 ? strength(rng) : float(std::pow(10.0, exponent(rng)));
    ASSERT_EQ(contestKey(1, a) > contestKey(2, b), a > b) << a << " " << b;
  }
}

TEST(FanRemap, GatherMatchesItsDefinitionOnTheDefaultSonar) {
  Case c;
  for (int s = 0; s <= 32; ++s) c.sector_begin.push_back(s * 16);
  expectGatherMatchesDefinition(c);
}

TEST(FanRemap, GatherMatchesItsDefinitionWithUnevenBeamsAndSectors) {
  Case c;
  c.config.num_beams = 97;
  c.config.bearing_spacing = BearingSpacing::kSine;
  c.config.max_range_m = 13.0;
  c.config.range_resolution_m = 0.05;  // 260 bins
  c.config.image_width_px = 301;       // odd, and finer than the beams at long range
  c.config.image_height_px = 177;
  c.sector_begin = {0, 1, 30, 31, 64, 97};
  expectGatherMatchesDefinition(c);
}

// The display's records hold a corner's offset within its sector in 14 bits; where a sector's
// beams span more cells (16 beams of 1250 bins), the offsets are kept apart.
TEST(FanRemap, GatherMatchesItsDefinitionWhereASectorSpansMoreCellsThanARecordHolds) {
  Case c;
  c.config.num_beams = 64;
  c.config.max_range_m = 12.5;
  c.config.range_resolution_m = 0.01;  // 1250 bins
  c.config.image_width_px = 200;
  c.config.image_height_px = 240;
  c.sector_begin = {0, 16, 32, 48, 64};
  expectGatherMatchesDefinition(c);
}

// The renderer gathers a sector as soon as the beams its pixels read are ready: beamsRead()
// must name every beam a sector's gather reads. Changing every other beam's cells changes
// nothing of the sector's pixels.
void expectGatherReadsOnlyItsBeams(const SonarConfig& config, const std::vector<int>& sector_begin) {
  const ProjectionModel model(config);
  const int beams = config.num_beams, bins = config.numRangeBins();
  const FanRemap remap(model, config.bearings(), bins, config.range_resolution_m, sector_begin);
  SonarFrame f, g;
  for (SonarFrame* h : {&f, &g}) sizeFrame(*h, beams, bins, config.image_width_px, config.image_height_px);
  randomPolar(f, 3);
  for (int s = 0; s < remap.sectors(); ++s) {
    SCOPED_TRACE(s);
    const auto [lo, hi] = remap.beamsRead(s);
    // Some of its own beams (near the apex a pixel spans many beams, so it can read far more).
    ASSERT_LE(lo, hi);
    EXPECT_LT(lo, sector_begin[size_t(s) + 1]);
    EXPECT_GE(hi, sector_begin[size_t(s)]);
    randomPolar(g, 100 + uint32_t(s));
    const size_t first = size_t(lo) * bins, last = size_t(hi + 1) * bins;
    std::copy(f.polar.begin() + first, f.polar.begin() + last, g.polar.begin() + first);
    std::copy(f.polar_u8.begin() + first, f.polar_u8.begin() + last, g.polar_u8.begin() + first);
    std::copy(f.polar_instance.begin() + first, f.polar_instance.begin() + last, g.polar_instance.begin() + first);
    std::copy(f.polar_range.begin() + first, f.polar_range.begin() + last, g.polar_range.begin() + first);
    remap.gather(f, s);
    remap.gather(g, s);
    ASSERT_EQ(f.fan, g.fan);
    ASSERT_EQ(f.fan_instance, g.fan_instance);
    ASSERT_EQ(f.fan_range, g.fan_range);
  }
}

TEST(FanRemap, ASectorsGatherReadsOnlyTheBeamsItNames) {
  std::vector<int> sector_begin;
  for (int s = 0; s <= 32; ++s) sector_begin.push_back(s * 16);
  expectGatherReadsOnlyItsBeams(SonarConfig{}, sector_begin);
  SonarConfig uneven;
  uneven.num_beams = 97;
  uneven.bearing_spacing = BearingSpacing::kSine;
  uneven.max_range_m = 13.0;
  uneven.range_resolution_m = 0.05;
  uneven.image_width_px = 301;
  uneven.image_height_px = 177;
  expectGatherReadsOnlyItsBeams(uneven, {0, 1, 30, 31, 64, 97});
}

TEST(FanRemap, PixelsOutsideAreWrittenUnlessTheFrameSaysTheyAreZeroForThisFan) {
  const SonarConfig config;
  const ProjectionModel model(config);
  std::vector<int> sector_begin;
  for (int s = 0; s <= 32; ++s) sector_begin.push_back(s * 16);
  const FanRemap remap(model, config.bearings(), config.numRangeBins(), config.range_resolution_m, sector_begin);
  const FanRemap same = remap;  // a copy is the same fan
  const FanRemap other(model, config.bearings(), config.numRangeBins(), config.range_resolution_m, sector_begin);
  EXPECT_EQ(same.id(), remap.id());
  EXPECT_NE(other.id(), remap.id());
  SonarFrame f;
  f.resize(config.num_beams, config.numRangeBins(), config.image_width_px, config.image_height_px);
  const auto staleOutside = [&](uint64_t zero_for) {
    std::fill(f.fan.begin(), f.fan.end(), uint8_t(0xab));
    remap.prepare(f);
    f.fan_zero_for = zero_for;
    for (int s = 0; s < remap.sectors(); ++s) remap.gather(f, s);
    return std::count(f.fan.begin(), f.fan.end(), uint8_t(0xab));
  };
  const long outside = long(f.fan.size() - remap.coveredPixels());
  EXPECT_EQ(staleOutside(0), 0);
  EXPECT_EQ(staleOutside(other.id()), 0);
  EXPECT_EQ(staleOutside(same.id()), outside);  // left alone, as the frame said
}

TEST(FanRemap, GatherMatchesItsDefinitionWhereTheFrameMarksEmptyBins) {
  Case c;
  for (int s = 0; s <= 32; ++s) c.sector_begin.push_back(s * 16);
  c.echo_extents = true;
  expectGatherMatchesDefinition(c);
  c.config.num_beams = 97;
  c.config.bearing_spacing = BearingSpacing::kSine;
  c.config.max_range_m = 13.0;
  c.config.range_resolution_m = 0.05;
  c.config.image_width_px = 301;
  c.config.image_height_px = 177;
  c.sector_begin = {0, 1, 30, 31, 64, 97};
  expectGatherMatchesDefinition(c);
}

}  // namespace
}  // namespace flsim
