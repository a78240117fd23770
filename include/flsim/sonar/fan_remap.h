#pragma once
// The polar -> fan remap, precomputed once per sonar config: each fan pixel stores the polar
// cell it samples and its bilinear weights, so forming the fan image is one gather per pixel.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "flsim/sonar/projection.h"
#include "flsim/sonar/sonar_frame.h"
#include "flsim/util/aligned_vector.h"

namespace flsim {

class FanRemap {
 public:
  FanRemap() = default;
  /// `bearings` ascending [rad]; bins of `bin_m` metres starting at range 0. The fan is split
  /// into azimuth sectors: sector s is formed from beams [sector_begin[s], sector_begin[s + 1])
  /// (ascending, from 0 to the number of beams), so a renderer that forms a sector's beams and
  /// its fan pixels on one thread keeps the polar data in that thread's cache.
  FanRemap(const ProjectionModel& model, const std::vector<double>& bearings, int bins, double bin_m,
           const std::vector<int>& sector_begin);

  /// Bilinear gather of a [beam][bin] array into a [v][u] image; pixels outside the fan get 0.
  template <typename In, typename Out>
  void bilinear(const In* polar, Out* fan, int row_begin, int row_end) const;
  /// Nearest-cell gather (for ids and ranges).
  template <typename T>
  void nearest(const T* polar, T* fan, int row_begin, int row_end) const;

  int sectors() const { return int(outside_begin_.size()) - 1; }
  /// The beams [first, last] whose polar cells gather(f, sector) reads (first > last: none).
  std::pair<int, int> beamsRead(int sector) const;

  /// Forms the fan images of `f` (fan, fan_instance, and fan_range if f.with_ranges, from
  /// polar_range, which must be there then) over one sector's pixels from its polar arrays:
  /// bilinear display values, and the ground truth. A fan pixel is often wider than a beam (at
  /// 5 m, one of 440 px spans 4 beams of 512), so sampling ids at the nearest cell would drop
  /// thin objects; instead every polar cell is splatted onto the pixel holding its centre and
  /// the pixel keeps the id and range of its strongest cell (by f.polar, among cells with an
  /// echo: it compares their contestKey()); pixels no cell centre falls in (where the polar grid
  /// is coarser than the fan) take the nearest cell. Pixels outside the fan get 0. Sectors are
  /// disjoint and together cover the image, so they can run in parallel. `f` must have been
  /// sized by SonarFrame::resize for this fan's sonar (and its range maps to match, if asked
  /// for). Pixels outside the fan are written only if f.fan_zero_for is not id(). Where `f` says
  /// which bins of each beam are empty (f.echo_lo / f.echo_hi, as the renderer fills them),
  /// pixels whose cells all lie in the sector's leading empty bins get 0 without their cells
  /// being read, and so do the pixels whose one cell is their nearest where that cell lies
  /// outside its beam's echo extent.
  void gather(SonarFrame& f, int sector) const;
  /// (gather() with or without the ranges.)
  template <bool kRanges>
  void gather(SonarFrame& f, int sector) const;

  /// Readies `f` for a gather of every sector that leaves it knowing where it is 0 for this fan
  /// (the caller then sets f.fan_zero_for = id()).
  void prepare(SonarFrame& f) const;

  /// Identifies this fan's geometry: remaps built apart have different ids, copies share one.
  uint64_t id() const { return id_; }
  int width() const { return width_; }
  int height() const { return height_; }
  /// Fan pixels inside the fan.
  size_t coveredPixels() const;

 private:
  uint64_t id_{0};
  int width_{0}, height_{0}, bins_{0};
  std::vector<int32_t> cell_;     // index of cell (b0, k0), -1 outside the fan
  std::vector<int32_t> nearest_;  // index of the nearest cell, -1 outside
  std::vector<float> wb_, wk_;    // weight of b0 + 1 and of k0 + 1
  std::vector<int32_t> db_;       // offset to beam b0 + 1 (0 at the last beam)
  std::vector<int32_t> dk_;       // offset to bin k0 + 1 (0 at the last bin)
  // The display's records, one per in-fan pixel: bits 0-13 the offset of its corner cell (b0,
  // k0) from the first cell of its sector's corner beams, bits 14-22 the weight of beam b0 + 1
  // and 23-31 that of bin k0 + 1, in 1/256 (so the blend is shifts, not divisions). Where a
  // sector's corner beams span more than 2^14 cells, the offsets are in display_cell_ instead
  // (and bits 0-13 are 0). A weight is 0 where its neighbour does not exist.
  static constexpr uint32_t kOffsetBits = 14, kOffsetMask = (1U << kOffsetBits) - 1;
  static constexpr uint32_t kWeightBits = 9, kWeightMask = (1U << kWeightBits) - 1;
  // Pixels outside the fan, as row spans [begin, end) per sector: sector s owns
  // outside_[outside_begin_[s] .. outside_begin_[s + 1]).
  struct Span {
    int32_t begin, end;
  };
  std::vector<Span> outside_;
  std::vector<int32_t> outside_begin_;
  // The display values: each sector's in-fan pixels in row order, as runs of consecutive
  // pixels (sector s owns runs [display_begin_[s], display_begin_[s + 1])). A run's pixels take
  // their records from display_records_ (and display_cell_) from `record` on, and a sector's
  // runs have their records back to back: the sector's pixels are blended in whole vectors,
  // then stored run by run.
  struct Run {
    int32_t pixel, count, record;
  };
  std::vector<Run> display_runs_;
  std::vector<int32_t> display_begin_;
  AlignedVector<uint32_t> display_records_;  // (each sector's from a multiple of 16 on)
  AlignedVector<int32_t> display_cell_;      // the corner offsets where they do not fit the records, else empty
  // The ground truth, one record per in-fan pixel, grouped by the number K of cells centred in
  // the pixel: a record of contests_[K] is {pixel, nearest cell, its K cells in cell order}. The
  // strongest of the K cells that has an echo wins, else the nearest cell. K = 0 also holds the
  // pixels whose one cell is their nearest (the answer either way), so they are mere copies.
  // Sector s owns records [contest_begin_[K][s], contest_begin_[K][s + 1]) of each K, in row
  // order, but for the copies: theirs are in cell order (beam by beam, from the far end), so
  // their reads stream along the beams' rows. Pixels with more than kMaxContest cells (near the apex, where a pixel
  // spans many beams) have records of their own in overflow_, {pixel, nearest cell, count, its cells in cell order};
  // sector s owns overflow_[overflow_begin_[s] .. overflow_begin_[s + 1]). For K > 0, reach_[K][i] is the highest bin
  // among the cells (and nearest cell) of record i of contests_[K] and of the records after it in its sector: it only
  // falls along a sector's records (they run from far range to the apex), so the records that read only bins below a
  // given one are a suffix, found by bisection. Overflow records carry theirs in the record.
  // Every record of sector s reads cells of beams [sector_beams_[2s], sector_beams_[2s + 1]].
  static constexpr int kMaxContest = 4;
  std::array<std::vector<int32_t>, kMaxContest + 1> contests_;
  std::array<std::vector<int32_t>, kMaxContest + 1> contest_begin_;
  std::array<std::vector<int32_t>, kMaxContest + 1> reach_;
  std::vector<int32_t> overflow_;  // {pixel, nearest, count, reach, cells...}
  std::vector<int32_t> overflow_begin_;
  std::vector<int32_t> sector_beams_;
  std::vector<int32_t> beams_read_;     // [2s], [2s + 1]: beamsRead(s)
  std::vector<int32_t> display_beams_;  // [2s], [2s + 1]: first and last beam of sector s's corner cells

  /// Bins below this are empty in every beam sector `s` reads (0 if `f` does not say).
  int emptyBelow(const SonarFrame& f, int sector) const;

  template <bool kRanges>
  void display(SonarFrame& f, int sector) const;
  // The copies of each sector as runs by beam: run i's records, [begin, end) of contests_[0], read
  // cells of beam `beam` from its far end. Sector s owns runs [copy_run_begin_[s],
  // copy_run_begin_[s + 1]).
  struct CopyRun {
    int32_t beam, begin, end;
  };
  std::vector<CopyRun> copy_runs_;
  std::vector<int32_t> copy_run_begin_;
  // Record groups whose suffix of empty water a frame keeps (SonarFrame::fan_zero_from): K = 1..4
  // (group K - 1) and the overflow (group kMaxContest).
  static constexpr size_t kGroups = kMaxContest + 1;
  /// Where `f` keeps the first record of `group` in `sector` from which it is 0 (null if `f`
  /// was not prepared for this fan's sectors).
  int32_t* zeroFrom(SonarFrame& f, int sector, size_t group) const {
    return f.fan_zero_from.size() == size_t(sectors()) * kGroups ? &f.fan_zero_from[size_t(sector) * kGroups + group]
                                                                 : nullptr;
  }
  /// Where `f` keeps the records of copy run `run` it last wrote from their cells (null if `f` was
  /// not prepared for this fan's runs).
  int32_t* copiesWritten(SonarFrame& f, int32_t run) const {
    return f.fan_copies_written.size() == 2 * copy_runs_.size() ? &f.fan_copies_written[2 * size_t(run)] : nullptr;
  }
  /// Whether `f` knows where it is 0 for this fan.
  bool knowsZeros(SonarFrame& f) const {
    return id_ != 0 && f.fan_zero_for == id_ && zeroFrom(f, 0, 0) && (copy_runs_.empty() || copiesWritten(f, 0));
  }
  /// The copies of `sector`: each run's records whose cells lie in their beam's echo extent (as
  /// `f` says; else all) are read, the rest are 0 (and left alone where `f` knows they are).
  template <bool kRanges>
  void copy(SonarFrame& f, int sector, bool knows_zeros) const;
  template <int K, bool kRanges>
  void settle(SonarFrame& f, int sector, int empty_below, bool knows_zeros) const;
  // The display value of a pixel from its record `q` and `w`, its four corners as bytes:
  // (b0, k0), (b0 + 1, k0), (b0, k0 + 1), (b0 + 1, k0 + 1). On uint32_t, or on vectors of them.
  // (The blend lies in [0, 255 << 16], so the unsigned arithmetic gives its bits exactly.)
  template <typename U>
  static U blend(U w, U q) {
    const U wb = (q >> kOffsetBits) & kWeightMask, wk = q >> (kOffsetBits + kWeightBits);
    const U a = w & 0xffU, d = (w >> 8) & 0xffU, b = (w >> 16) & 0xffU, e = w >> 24;
    const U top = (a << 8) + (b - a) * wk, bot = (d << 8) + (e - d) * wk;
    return ((top << 8) + (bot - top) * wb + 32768U) >> 16;  // rounded
  }
};

template <typename In, typename Out>
void FanRemap::bilinear(const In* polar, Out* fan, int row_begin, int row_end) const {
  for (int v = row_begin; v < row_end; ++v) {
    for (int u = 0; u < width_; ++u) {
      const size_t p = size_t(v) * width_ + u;
      const int32_t c = cell_[p];
      if (c < 0) {
        fan[p] = Out(0);
        continue;
      }
      const float wb = wb_[p], wk = wk_[p];
      const float a = float(polar[c]), b = float(polar[c + dk_[p]]);
      const float d = float(polar[c + db_[p]]), e = float(polar[c + db_[p] + dk_[p]]);
      const float val = (1 - wb) * ((1 - wk) * a + wk * b) + wb * ((1 - wk) * d + wk * e);
      if constexpr (sizeof(Out) == 1)
        fan[p] = Out(val + 0.5f);
      else
        fan[p] = Out(val);
    }
  }
}

template <typename T>
void FanRemap::nearest(const T* polar, T* fan, int row_begin, int row_end) const {
  for (int v = row_begin; v < row_end; ++v)
    for (int u = 0; u < width_; ++u) {
      const size_t p = size_t(v) * width_ + u;
      fan[p] = nearest_[p] < 0 ? T(0) : polar[nearest_[p]];
    }
}

}  // namespace flsim
