#include "flsim/sonar/fan_remap.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "flsim/util/error.h"
#include "flsim/util/prefetch.h"

namespace flsim {
namespace {

// One step of a pixel's ground-truth contest: `cell` wins if it has an echo (an instance) and is
// stronger than the best so far, which its contest key says (see contestKey; start from
// best_key 0). Selects, not branches, as which cell wins is unpredictable: masks, as GCC made
// the ternaries of a two-cell contest's second step a branch. (The keys are formed here from
// the cells' ids and strengths: kept in an array of their own, written by the leakage, they cost
// a frame 1 MB more to move through the cache and made it slower.)
inline void contest(int32_t cell, const uint16_t* __restrict id, const float* __restrict strength, int32_t& best,
                    uint32_t& best_key) {
  const uint32_t k = contestKey(id[cell], strength[cell]);
  const int32_t take = -int32_t(k > best_key);  // all ones or 0
  best_key = std::max(k, best_key);
  best = (cell & take) | (best & ~take);
}

// The winning cell of a pixel with `count` cells: the strongest that has an echo, else its
// nearest cell.
inline int32_t winner(const int32_t* __restrict cells, int count, int32_t nearest, const uint16_t* __restrict id,
                      const float* __restrict strength) {
  int32_t best = nearest;
  uint32_t best_key = 0;
  for (int j = 0; j < count; ++j) contest(cells[j], id, strength, best, best_key);
  return best;
}

uint64_t nextId() {
  static std::atomic<uint64_t> last{0};
  return ++last;
}

}  // namespace

FanRemap::FanRemap(const ProjectionModel& model, const std::vector<double>& bearings, int bins, double bin_m,
                   const std::vector<int>& sector_begin)
    : id_(nextId()), width_(int(model.width)), height_(int(model.height)), bins_(bins) {
  const size_t n = size_t(width_) * height_;
  cell_.assign(n, -1);
  nearest_.assign(n, -1);
  wb_.assign(n, 0.0f);
  wk_.assign(n, 0.0f);
  db_.assign(n, 0);
  dk_.assign(n, 0);
  std::vector<uint32_t> weights(n, 0);  // compact: beam weight, bin weight << kWeightBits
  const int beams = int(bearings.size());
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) {
      const Spherical s = pixelToPolar(model, Vector2(u + 0.5, v + 0.5));
      if (!inFan(model, s.range, s.azimuth)) continue;
      const size_t p = size_t(v) * width_ + u;
      // Fractional beam index between the two bracketing beam centres (clamped at the edges).
      const auto it = std::upper_bound(bearings.begin(), bearings.end(), s.azimuth);
      int b0 = int(it - bearings.begin()) - 1;
      double fb = 0.0;
      if (b0 < 0) {
        b0 = 0;
      } else if (b0 >= beams - 1) {
        b0 = beams - 1;
      } else {
        fb = (s.azimuth - bearings[size_t(b0)]) / (bearings[size_t(b0) + 1] - bearings[size_t(b0)]);
      }
      // Bin k is centred on (k + 0.5) bin_m.
      const double fk_all = std::clamp(s.range / bin_m - 0.5, 0.0, double(bins - 1));
      const int k0 = std::min(int(fk_all), bins - 1);
      const double fk = fk_all - k0;
      cell_[p] = b0 * bins + k0;
      db_[p] = b0 + 1 < beams ? bins : 0;
      dk_[p] = k0 + 1 < bins ? 1 : 0;
      wb_[p] = float(fb);
      wk_[p] = float(fk);
      const int bn = std::min(beams - 1, b0 + (fb >= 0.5 ? 1 : 0));
      const int kn = std::min(bins - 1, std::max(0, int(std::floor(s.range / bin_m))));
      nearest_[p] = bn * bins + kn;
      weights[p] = uint32_t(std::lround(fb * 256.0)) | uint32_t(std::lround(fk * 256.0)) << kWeightBits;
    }

  // Splat lists, grouped by pixel (counting sort keeps the cell order within a pixel).
  std::vector<std::pair<int32_t, int32_t>> pairs;  // (pixel, cell)
  for (int b = 0; b < beams; ++b)
    for (int k = 0; k < bins; ++k) {
      const double range = (k + 0.5) * bin_m;
      if (!inFan(model, range, bearings[size_t(b)])) continue;
      const Vector2 uv = polarToPixel(model, range, bearings[size_t(b)]);
      const int u = int(std::floor(uv.x())), v = int(std::floor(uv.y()));
      if (u < 0 || v < 0 || u >= width_ || v >= height_ || cell_[size_t(v) * width_ + u] < 0) continue;
      pairs.emplace_back(v * width_ + u, b * bins + k);
    }
  // Cells whose centre falls in each pixel, as a compressed list (pixel p owns
  // splat_cells[splat_begin[p] .. splat_begin[p + 1])), in cell order.
  std::vector<int32_t> splat_begin(n + 1, 0), splat_cells(pairs.size());
  for (const auto& pc : pairs) ++splat_begin[size_t(pc.first) + 1];
  for (size_t p = 0; p < n; ++p) splat_begin[p + 1] += splat_begin[p];
  std::vector<int32_t> fill(splat_begin.begin(), splat_begin.end() - 1);
  for (const auto& pc : pairs) splat_cells[size_t(fill[size_t(pc.first)]++)] = pc.second;

  // Sector of every pixel: that of the beam bracketing its azimuth (clamped to the fan's
  // edges outside it). Along a row the azimuth falls monotonically with u, so each sector's
  // pixels in a row are one interval.
  const int sectors = int(sector_begin.size()) - 1;
  if (sectors < 1 || sector_begin.front() != 0 || sector_begin.back() != beams)
    throw Error("fan remap: sectors must cover the beams");
  std::vector<int> sector_of_beam(size_t(beams), 0);
  for (int s = 0; s < sectors; ++s)
    for (int b = sector_begin[size_t(s)]; b < sector_begin[size_t(s) + 1]; ++b) sector_of_beam[size_t(b)] = s;
  std::vector<int> pixel_sector(n, 0);
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) {
      const size_t p = size_t(v) * width_ + u;
      int b = cell_[p] >= 0 ? cell_[p] / bins : -1;
      if (b < 0) {
        const double theta = pixelToPolar(model, Vector2(u + 0.5, v + 0.5)).azimuth;
        b = int(std::upper_bound(bearings.begin(), bearings.end(), theta) - bearings.begin()) - 1;
        b = std::clamp(b, 0, beams - 1);
      }
      pixel_sector[p] = sector_of_beam[size_t(b)];
    }
  // Ground-truth records sector by sector, each sector's pixels in row order.
  std::vector<std::vector<int32_t>> by_sector{size_t(sectors)};
  for (size_t p = 0; p < n; ++p) by_sector[size_t(pixel_sector[p])].push_back(int32_t(p));
  for (auto& begin : contest_begin_) begin.assign(size_t(sectors) + 1, 0);
  outside_begin_.assign(size_t(sectors) + 1, 0);
  overflow_begin_.assign(size_t(sectors) + 1, 0);
  sector_beams_.assign(2 * size_t(sectors), 0);
  for (int s = 0; s < sectors; ++s) {
    int beam_lo = beams, beam_hi = -1;
    // The highest bin a record reads (and the beams it reads widen the sector's).
    const auto reach = [&](int32_t nearest, const int32_t* cells, int count) {
      int k = nearest % bins;
      beam_lo = std::min(beam_lo, nearest / bins), beam_hi = std::max(beam_hi, nearest / bins);
      for (int j = 0; j < count; ++j) {
        k = std::max(k, cells[j] % bins);
        beam_lo = std::min(beam_lo, cells[j] / bins), beam_hi = std::max(beam_hi, cells[j] / bins);
      }
      return k;
    };
    for (const int32_t p : by_sector[size_t(s)]) {
      const size_t q = size_t(p);
      if (cell_[q] < 0) {  // outside: extend the sector's last span or start one
        if (!outside_.empty() && size_t(outside_begin_[size_t(s)]) < outside_.size() && outside_.back().end == p &&
            p % width_ != 0)
          ++outside_.back().end;
        else
          outside_.push_back({p, p + 1});
        continue;
      }
      const int32_t* first = splat_cells.data() + splat_begin[q];
      const int count = splat_begin[q + 1] - splat_begin[q];
      const int32_t top = reach(nearest_[q], first, count);
      if (count > kMaxContest) {
        overflow_.insert(overflow_.end(), {p, nearest_[q], count, top});
        overflow_.insert(overflow_.end(), first, first + count);
        continue;
      }
      const bool copy = count == 1 && *first == nearest_[q];  // its one cell is the answer either way
      const size_t K = copy ? 0 : size_t(count);
      contests_[K].insert(contests_[K].end(), {p, nearest_[q]});
      if (!copy) contests_[K].insert(contests_[K].end(), first, first + count);
      if (K > 0) reach_[K].push_back(top);
    }
    outside_begin_[size_t(s) + 1] = int32_t(outside_.size());
    // The copies in cell order (beam by beam, each from its far end): their reads of the cells
    // stream along the beams' rows instead of jumping from beam to beam as the pixels of a row
    // do. (The other groups' reads are no faster so, and they keep their suffixes of empty water.)
    {
      const auto from = contests_[0].begin() + 2 * std::ptrdiff_t(contest_begin_[0][size_t(s)]);
      std::vector<std::pair<int32_t, int32_t>> copies;  // (cell, pixel)
      for (auto c = from; c != contests_[0].end(); c += 2) copies.emplace_back(c[1], c[0]);
      std::sort(copies.begin(), copies.end(), [&](const auto& a, const auto& b) {
        const int32_t beam_a = a.first / bins, beam_b = b.first / bins;
        return beam_a != beam_b ? beam_a < beam_b : a.first > b.first;
      });
      auto c = from;
      for (const auto& [cell, pixel] : copies) *c++ = pixel, *c++ = cell;
      // Their runs by beam.
      copy_run_begin_.push_back(int32_t(copy_runs_.size()));
      for (int32_t i = contest_begin_[0][size_t(s)], end = int32_t(contests_[0].size() / 2); i < end; ++i) {
        const int32_t beam = contests_[0][2 * size_t(i) + 1] / bins;
        if (size_t(copy_run_begin_.back()) == copy_runs_.size() || copy_runs_.back().beam != beam)
          copy_runs_.push_back({beam, i, i + 1});
        else
          ++copy_runs_.back().end;
      }
    }
    // Each record's reach becomes the highest over it and the sector's records after it.
    for (size_t k = 0; k <= size_t(kMaxContest); ++k) {
      contest_begin_[k][size_t(s) + 1] = int32_t(contests_[k].size() / (2 + k));
      if (k == 0) continue;
      std::vector<int32_t>& r = reach_[k];
      const int32_t begin = contest_begin_[k][size_t(s)];
      for (int32_t i = int32_t(r.size()) - 2; i >= begin; --i) r[size_t(i)] = std::max(r[size_t(i)], r[size_t(i) + 1]);
    }
    std::vector<size_t> heads;
    for (size_t i = size_t(overflow_begin_[size_t(s)]); i < overflow_.size(); i += 4 + size_t(overflow_[i + 2]))
      heads.push_back(i);
    for (size_t h = heads.size(); h-- > 1;)
      overflow_[heads[h - 1] + 3] = std::max(overflow_[heads[h - 1] + 3], overflow_[heads[h] + 3]);
    overflow_begin_[size_t(s) + 1] = int32_t(overflow_.size());
    sector_beams_[2 * size_t(s)] = beam_lo <= beam_hi ? beam_lo : 0;
    sector_beams_[2 * size_t(s) + 1] = beam_lo <= beam_hi ? beam_hi : -1;
  }
  copy_run_begin_.push_back(int32_t(copy_runs_.size()));

  // Display runs: each sector's in-fan pixels in row order, as runs of consecutive pixels.
  display_begin_.assign(size_t(sectors) + 1, 0);
  std::vector<int32_t> pixel_of;                        // each record's pixel
  std::vector<std::pair<int32_t, int32_t>> records_of;  // each sector's records [first, end)
  for (int s = 0; s < sectors; ++s) {
    // Each sector's records from a multiple of 16 on (after unused ones), so its vectors of 16
    // records are whole cache lines.
    while (pixel_of.size() % 16 != 0) pixel_of.push_back(-1);
    const int32_t first = int32_t(pixel_of.size());
    for (const int32_t p : by_sector[size_t(s)]) {
      const size_t q = size_t(p);
      if (cell_[q] < 0) continue;
      const bool extend = size_t(display_begin_[size_t(s)]) < display_runs_.size() &&
                          display_runs_.back().pixel + display_runs_.back().count == p && p % width_ != 0;
      if (extend)
        ++display_runs_.back().count;
      else
        display_runs_.push_back({p, 1, int32_t(pixel_of.size())});
      pixel_of.push_back(p);
    }
    display_begin_[size_t(s) + 1] = int32_t(display_runs_.size());
    records_of.emplace_back(first, int32_t(pixel_of.size()));
  }
  // The beams each sector's gather reads: its ground-truth records' and its display corners'
  // (each corner with the next beam, where there is one).
  beams_read_.assign(2 * size_t(sectors), 0);
  display_beams_.assign(2 * size_t(sectors), 0);
  for (int s = 0; s < sectors; ++s) {
    int lo = sector_beams_[2 * size_t(s)], hi = sector_beams_[2 * size_t(s) + 1];
    if (lo > hi) lo = beams, hi = -1;
    const auto [first, end] = records_of[size_t(s)];
    if (first < end) {
      int corner_lo = beams, corner_hi = -1;
      for (int32_t i = first; i < end; ++i) {
        const int b = cell_[size_t(pixel_of[size_t(i)])] / bins;
        corner_lo = std::min(corner_lo, b), corner_hi = std::max(corner_hi, b);
        lo = std::min(lo, b);
        hi = std::max(hi, std::min(b + 1, beams - 1));
      }
      display_beams_[2 * size_t(s)] = corner_lo;
      display_beams_[2 * size_t(s) + 1] = corner_hi;
    }
    beams_read_[2 * size_t(s)] = lo <= hi ? lo : 0;
    beams_read_[2 * size_t(s) + 1] = lo <= hi ? hi : -1;
  }
  // The display records: the weights, and the corner's offset from its sector's first corner
  // cell, in the record where every sector's fits (else in display_cell_).
  bool fits = true;
  for (int s = 0; s < sectors; ++s)
    fits = fits && size_t(display_beams_[2 * size_t(s) + 1] - display_beams_[2 * size_t(s)] + 1) * size_t(bins) <=
                       size_t(kOffsetMask) + 1;
  display_records_.assign(pixel_of.size(), 0);
  if (!fits) display_cell_.assign(pixel_of.size(), 0);
  for (int s = 0; s < sectors; ++s) {
    const int32_t base = display_beams_[2 * size_t(s)] * bins;
    for (int32_t i = records_of[size_t(s)].first; i < records_of[size_t(s)].second; ++i) {
      const size_t q = size_t(pixel_of[size_t(i)]);
      const int32_t offset = cell_[q] - base;
      display_records_[size_t(i)] = weights[q] << kOffsetBits | (fits ? uint32_t(offset) : 0U);
      if (!fits) display_cell_[size_t(i)] = offset;
    }
  }
}

std::pair<int, int> FanRemap::beamsRead(int sector) const {
  return {beams_read_[2 * size_t(sector)], beams_read_[2 * size_t(sector) + 1]};
}

void FanRemap::gather(SonarFrame& f, int sector) const {
  if (f.width != width_ || f.height != height_ || f.bins != bins_)
    throw Error("fan remap: the frame was sized for another sonar config");
  if (!f.with_ranges) return gather<false>(f, sector);
  if (!f.rangeMapsSized())
    throw Error("fan remap: the frame asks for its range maps but their arrays were not sized for them");
  gather<true>(f, sector);
}

template <bool kRanges>
void FanRemap::gather(SonarFrame& f, int sector) const {
  const bool knows_zeros = knowsZeros(f);
  const int32_t spans_end = outside_begin_[size_t(sector) + (knows_zeros ? 0 : 1)];
  for (int32_t i = outside_begin_[size_t(sector)]; i < spans_end; ++i) {
    const Span& span = outside_[size_t(i)];
    std::fill(f.fan.begin() + span.begin, f.fan.begin() + span.end, uint8_t(0));
    std::fill(f.fan_instance.begin() + span.begin, f.fan_instance.begin() + span.end, uint16_t(0));
    if constexpr (kRanges) std::fill(f.fan_range.begin() + span.begin, f.fan_range.begin() + span.end, 0.0f);
  }
  display<kRanges>(f, sector);
  const int empty_below = emptyBelow(f, sector);
  copy<kRanges>(f, sector, knows_zeros);
  settle<1, kRanges>(f, sector, empty_below, knows_zeros);
  settle<2, kRanges>(f, sector, empty_below, knows_zeros);
  settle<3, kRanges>(f, sector, empty_below, knows_zeros);
  settle<4, kRanges>(f, sector, empty_below, knows_zeros);
  // Pixels with more cells than that.
  const float* __restrict strength = f.polar.data();
  const uint16_t* __restrict pid = f.polar_instance.data();
  const int32_t* r = overflow_.data() + overflow_begin_[size_t(sector)];
  const int32_t* const end = overflow_.data() + overflow_begin_[size_t(sector) + 1];
  for (; r != end && r[3] >= empty_below; r += 4 + r[2]) {
    const size_t p = size_t(r[0]);
    const int32_t best = winner(r + 4, r[2], r[1], pid, strength);
    f.fan_instance[p] = pid[best];
    if constexpr (kRanges) f.fan_range[p] = f.polar_range[size_t(best)];
  }
  // Every cell empty: 0, up to where the frame is known to be 0 already.
  int32_t* zero_from = zeroFrom(f, sector, kGroups - 1);
  const int32_t split = int32_t(r - overflow_.data());
  const int32_t* const zero_end = knows_zeros ? overflow_.data() + std::max(split, *zero_from) : end;
  for (; r < zero_end; r += 4 + r[2]) {
    f.fan_instance[size_t(r[0])] = kNoEcho;
    if constexpr (kRanges) f.fan_range[size_t(r[0])] = 0.0f;
  }
  if (zero_from) *zero_from = split;
}

void FanRemap::prepare(SonarFrame& f) const {
  const size_t n = size_t(sectors()) * kGroups;
  if (f.fan_zero_from.size() != n || f.fan_copies_written.size() != 2 * copy_runs_.size()) {
    f.fan_zero_for = 0;
    f.fan_zero_from.assign(n, 0);
    f.fan_copies_written.assign(2 * copy_runs_.size(), 0);
  }
}

int FanRemap::emptyBelow(const SonarFrame& f, int sector) const {
  const size_t beams = f.echo_lo.size();
  if (beams != size_t(f.beams) || f.echo_hi.size() != beams) return 0;
  int below = bins_;
  for (int b = sector_beams_[2 * size_t(sector)]; b <= sector_beams_[2 * size_t(sector) + 1]; ++b)
    below = std::min(below, f.echo_lo[size_t(b)] < f.echo_hi[size_t(b)] ? f.echo_lo[size_t(b)] : bins_);
  return below;
}

template <bool kRanges>
void FanRemap::display(SonarFrame& f, int sector) const {
  const int32_t run_begin = display_begin_[size_t(sector)], run_end = display_begin_[size_t(sector) + 1];
  if (run_begin == run_end) return;
  const uint8_t* __restrict pu8 = f.polar_u8.data();
  uint8_t* __restrict out = f.fan.data();
  // As a run is placed, the lines of its ground truth are asked for (for writing), so the
  // settle that follows finds them in cache. Its writes come first in a frame to those lines,
  // which the rest of the last frame had pushed out; they were 85 % of the copies' time. Spread
  // over the runs, the misses overlap the display's work (frame -1 %); asked for all at once
  // at the gather's start, they made it slower.
  const auto prefetchGroundTruth = [&](const Run& run) {
    prefetchForWrite(f.fan_instance.data() + run.pixel, f.fan_instance.data() + run.pixel + run.count);
    if constexpr (kRanges) prefetchForWrite(f.fan_range.data() + run.pixel, f.fan_range.data() + run.pixel + run.count);
  };
  // The sector's corner beams as beam pairs, in a row of their own: word (b, k) holds cells
  // (b, k) and (b + 1, k) (0 for a beam past the last), so a word and the next hold a pixel's
  // four corners. One spare word: the last cell's bin neighbour (weight 0) is read with it.
  const int beam_lo = display_beams_[2 * size_t(sector)], beam_hi = display_beams_[2 * size_t(sector) + 1];
  const int beams = f.beams;
  thread_local AlignedVector<uint16_t> pair_rows;
  pair_rows.resize(size_t(beam_hi - beam_lo + 1) * size_t(bins_) + 1);
  uint16_t* __restrict pairs = pair_rows.data();
  for (int b = beam_lo; b <= beam_hi; ++b) {
    const uint8_t* __restrict a = pu8 + size_t(b) * size_t(bins_);
    uint16_t* __restrict to = pairs + size_t(b - beam_lo) * size_t(bins_);
    if (b + 1 < beams) {  // (else the pixels' beam weight is 0)
      const uint8_t* __restrict next = a + bins_;
      for (int k = 0; k < bins_; ++k) to[k] = uint16_t(a[k] | next[k] << 8);
    } else {
      for (int k = 0; k < bins_; ++k) to[k] = a[k];
    }
  }
  pairs[pair_rows.size() - 1] = 0;
  // The sector's pixels have their records back to back, run after run.
  const int32_t first = display_runs_[size_t(run_begin)].record;
  const uint32_t* __restrict records = display_records_.data() + first;
  const int32_t* __restrict cells = display_cell_.empty() ? nullptr : display_cell_.data() + first;
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__)
  // All of the sector's values first, 16 pixels to a vector, into a row of their own; then each
  // run's from that row into the image. A run is 8 pixels on average (a sector's share of an
  // image row), so blending run by run left half of every vector empty, and a gather costs
  // the same for an empty lane as for a full one: the gathers were most of this loop's time.
  // Per vector: the four corners of each pixel in one gather of the beam-pair words (from the
  // bytes of polar_u8 it took two gathers, a cell and its bin neighbour in each beam: the pairs,
  // built in L1, made the frame 4.5 % faster), then the blend in 32-bit lanes.
  const Run& last_run = display_runs_[size_t(run_end) - 1];
  const int n = last_run.record + last_run.count - first;
  thread_local AlignedVector<uint8_t> row;
  if (row.size() < size_t(n) + 16) row.resize(size_t(n) + 16);
  uint8_t* __restrict values = row.data();
  using Vec16u = uint32_t __attribute__((vector_size(64)));
  using Vec16b = uint8_t __attribute__((vector_size(16)));
  for (int j = 0; j < n; j += 16) {
    const __mmask16 lanes = _cvtu32_mask16((1U << std::min(16, n - j)) - 1U);
    const Vec16u q = Vec16u(_mm512_maskz_loadu_epi32(lanes, records + j));
    Vec16u c = q & kOffsetMask;
    if (cells) c += Vec16u(_mm512_maskz_loadu_epi32(lanes, cells + j));
    const Vec16u w = Vec16u(_mm512_mask_i32gather_epi32(__m512i(Vec16u{}), lanes, __m512i(c), pairs, 2));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(values + j), __m128i(__builtin_convertvector(blend(w, q), Vec16b)));
  }
  for (int32_t i = run_begin; i < run_end; ++i) {
    const Run run = display_runs_[size_t(i)];
    const uint8_t* from = values + (run.record - first);
    prefetchGroundTruth(run);
    for (int j = 0; j < run.count; j += 16) {
      const __mmask16 lanes = _cvtu32_mask16((1U << std::min(16, run.count - j)) - 1U);
      _mm_mask_storeu_epi8(out + run.pixel + j, lanes, _mm_maskz_loadu_epi8(lanes, from + j));
    }
  }
#else
  for (int32_t i = run_begin; i < run_end; ++i) {
    const Run run = display_runs_[size_t(i)];
    const int32_t r = run.record - first;
    prefetchGroundTruth(run);
    for (int j = 0; j < run.count; ++j) {
      const uint32_t q = records[r + j], c = (q & kOffsetMask) + (cells ? uint32_t(cells[r + j]) : 0U);
      out[run.pixel + j] = uint8_t(blend(uint32_t(pairs[c]) | uint32_t(pairs[c + 1]) << 16, q));
    }
  }
#endif
}

template <bool kRanges>
void FanRemap::copy(SonarFrame& f, int sector, bool knows_zeros) const {
  const uint16_t* __restrict pid = f.polar_instance.data();
  [[maybe_unused]] const float* __restrict prange = f.polar_range.data();
  uint16_t* __restrict fid = f.fan_instance.data();
  [[maybe_unused]] float* __restrict frange = f.fan_range.data();
  const int32_t* const records = contests_[0].data();
  const bool extents = f.echo_lo.size() == size_t(f.beams) && f.echo_hi.size() == size_t(f.beams);
  for (int32_t i = copy_run_begin_[size_t(sector)]; i < copy_run_begin_[size_t(sector) + 1]; ++i) {
    const CopyRun& run = copy_runs_[size_t(i)];
    // The cells [lo, hi) of the beam that may hold an echo. The run's cells descend, so the
    // records that read them are [read_begin, read_end); the others' cells are 0 (a beam's rows
    // are 0 outside its echo extent). Those out in the empty water are mostly not in the cache
    // (no stage of this frame wrote them): a third of the copies, and most of their time.
    const int32_t row = run.beam * bins_;
    int32_t lo = row, hi = row + bins_;
    if (extents) lo = row + f.echo_lo[size_t(run.beam)], hi = std::max(lo, row + f.echo_hi[size_t(run.beam)]);
    int32_t read_begin = run.begin;
    while (read_begin < run.end && records[2 * read_begin + 1] >= hi) ++read_begin;
    int32_t read_end = read_begin;
    for (; read_end < run.end; ++read_end) {
      const int32_t p = records[2 * read_end], c = records[2 * read_end + 1];
      if (c < lo) break;
      fid[p] = pid[c];
      if constexpr (kRanges) frange[p] = prange[c];
    }
    // The others 0, but for those the frame knows are: all but what its last render wrote.
    int32_t* written = copiesWritten(f, i);
    const int32_t was_begin = knows_zeros ? written[0] : run.begin, was_end = knows_zeros ? written[1] : run.end;
    const auto zero = [&](int32_t from, int32_t to) {
      for (int32_t j = from; j < to; ++j) {
        fid[records[2 * j]] = kNoEcho;
        if constexpr (kRanges) frange[records[2 * j]] = 0.0f;
      }
    };
    zero(was_begin, std::min(was_end, read_begin));
    zero(std::max(was_begin, read_end), was_end);
    if (written) written[0] = read_begin, written[1] = read_end;
  }
}

template <int K, bool kRanges>
void FanRemap::settle(SonarFrame& f, int sector, int empty_below, bool knows_zeros) const {
  const float* __restrict strength = f.polar.data();
  const uint16_t* __restrict pid = f.polar_instance.data();
  [[maybe_unused]] const float* __restrict prange = f.polar_range.data();
  uint16_t* __restrict fid = f.fan_instance.data();
  [[maybe_unused]] float* __restrict frange = f.fan_range.data();
  static_assert(K >= 1 && K <= kMaxContest, "the copies (K = 0) are copy()'s");
  constexpr int kStride = 2 + K;
  const std::vector<int32_t>& records = contests_[K];
  const int32_t first = contest_begin_[K][size_t(sector)], last = contest_begin_[K][size_t(sector) + 1];
  // Records from `split` on read only empty cells.
  const int32_t* reach = reach_[K].data();
  const int32_t split =
      int32_t(std::partition_point(reach + first, reach + last, [&](int32_t k) { return k >= empty_below; }) - reach);
  const int32_t* __restrict r = records.data() + size_t(first) * kStride;
  const int32_t* const mid = records.data() + size_t(split) * kStride;
  const int32_t* const end = records.data() + size_t(last) * kStride;
  for (; r != mid; r += kStride) {
    const int32_t best = winner(r + 2, K, r[1], pid, strength);
    fid[r[0]] = pid[best];
    if constexpr (kRanges) frange[r[0]] = prange[best];
  }
  // 0, up to where the frame is known to be 0 already (from its last render with this fan).
  int32_t* zero_from = zeroFrom(f, sector, size_t(K) - 1);
  const int32_t* const zero_end = knows_zeros ? records.data() + size_t(std::max(split, *zero_from)) * kStride : end;
  for (; r < zero_end; r += kStride) {
    fid[r[0]] = kNoEcho;
    if constexpr (kRanges) frange[r[0]] = 0.0f;
  }
  if (zero_from) *zero_from = split;
}

size_t FanRemap::coveredPixels() const {
  return size_t(std::count_if(cell_.begin(), cell_.end(), [](int32_t c) { return c >= 0; }));
}

}  // namespace flsim
