#pragma once
// A fast PNG encoder for 8-bit grey images, the dataset's hot path. OpenCV (libpng) picks a
// filter per row by trying all five, which costs more than compressing: on 440 x 512 sonar fans
// it takes ~2.5-3.7 ms per image at zlib level 1. One fixed "Up" filter and zlib level 1 with
// Z_RLE take ~1.1 ms for files ~3-5% larger (docs/dataset.md has the measurements). The output
// is a plain PNG (IHDR, one IDAT, IEND) that every decoder reads.
#include <cstdint>
#include <string>

#include "flsim/util/image_io.h"

namespace flsim {

/// PNG bytes of a `width` x `height` 8-bit grey image stored row-major with `stride` bytes per
/// row. `options.compression_level` is the zlib level (0..9); `fast_strategy` selects Z_RLE.
/// Throws Error when zlib fails.
std::string encodeGrayPng(const uint8_t* pixels, int width, int height, int stride, const PngOptions& options);

}  // namespace flsim
