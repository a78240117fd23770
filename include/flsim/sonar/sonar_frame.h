#pragma once
// One rendered frame: the state a render writes into. Allocated once per size and reused, so
// rendering a stream of frames allocates nothing. Polar arrays are beam-major
// ([beam][bin], beams in ascending bearing: starboard first); fan arrays are row-major
// ([v][u], apex at the bottom centre, starboard on the right).
#include <cstdint>
#include <cstring>
#include <vector>

#include "flsim/util/aligned_vector.h"

namespace flsim {

/// Ground-truth instance ids: 0 no echo, 1 seabed, 2 + j asset j.
constexpr uint16_t kNoEcho = 0;
constexpr uint16_t kSeabedInstance = 1;
constexpr uint16_t assetInstance(size_t j) {
  return static_cast<uint16_t>(2 + j);
}

/// A polar cell's rank in the fan's ground-truth contest: 0 without an echo (`instance` 0), else
/// the bits of its (non-negative) `strength` plus 1, which order as the strengths do: one
/// comparison in place of two per contested cell.
inline uint32_t contestKey(uint16_t instance, float strength) {
  uint32_t bits;
  std::memcpy(&bits, &strength, sizeof bits);
  return instance != kNoEcho ? bits + 1U : 0U;
}

/// The [beam][bin] and [v][u] arrays start on a cache line (AlignedVector), so the renderer's
/// 64-byte vectors over whole rows never straddle two lines.
struct SonarFrame {
  int beams{0}, bins{0}, width{0}, height{0};
  AlignedVector<float> polar;              // linear intensity after TVG (what is compressed)
  AlignedVector<uint8_t> polar_u8;         // display value
  AlignedVector<uint16_t> polar_instance;  // strongest-return instance id
  AlignedVector<float> polar_range;        // [m] range of that return (0 = none); with_ranges
  AlignedVector<uint8_t> fan;
  AlignedVector<uint16_t> fan_instance;
  AlignedVector<float> fan_range;  // [m] range of the return whose id fan_instance holds; with_ranges
  /// Set before a render to have it form the ground-truth range maps too, polar_range and
  /// fan_range, with the ids (the fan's in the same pass). Off by default, and a render then
  /// leaves both empty, so they never hold another frame's ranges: the datasets' labels and the
  /// missions' perception read the ids, only the writers of frame files the ranges, and forming
  /// them cost 5 % of a frame.
  bool with_ranges{false};
  AlignedVector<float> fan_intensity;  // linear intensity, bilinear (only if requested)
  /// The FanRemap::id() of the fan for which this frame knows where its fan arrays are 0 (0:
  /// for none): the pixels outside the fan (40% of the default image), and in each sector the
  /// ground-truth records from fan_zero_from on (the empty water before the first echo). A
  /// render sets it, and the next with the same fan leaves those pixels alone. Whatever else
  /// writes into fan, fan_instance or fan_range must set it to 0.
  uint64_t fan_zero_for{0};
  std::vector<int32_t> fan_zero_from;
  /// With fan_zero_for: per run of a sector's single-cell records (FanRemap), the records [first,
  /// end) its last render wrote from their cells; the run's others are 0.
  std::vector<int32_t> fan_copies_written;

  // Scratch (kept to avoid reallocation).
  AlignedVector<float> echo;              // [beam][bin] accumulated echo before leakage
  AlignedVector<float> sector_sums;       // [sector][bin] echo summed over each sector's beams
  std::vector<int32_t> echo_lo, echo_hi;  // [beam] echo is exactly 0 outside bins [lo, hi)
  /// Whether echo, polar_instance and polar_range (when formed) are known to be 0 outside bins
  /// [echo_lo[b], echo_hi[b]) of each beam b. A render leaves them so, and the next clears only
  /// those bins before it forms a beam. Whatever else writes into those arrays (or into echo_lo
  /// and echo_hi) must set it to false.
  bool polar_rows_known{false};
  /// Whether polar_range and fan_range hold the ranges of the last render (it asked for them).
  bool ranges_formed{false};

  void resize(int n_beams, int n_bins, int w, int h);
  /// Whether the range maps are sized for this frame's polar and fan arrays.
  bool rangeMapsSized() const { return polar_range.size() == polar.size() && fan_range.size() == fan.size(); }
  size_t polarIndex(int beam, int bin) const { return size_t(beam) * size_t(bins) + size_t(bin); }
};

}  // namespace flsim
