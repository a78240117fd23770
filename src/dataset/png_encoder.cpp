#include "flsim/dataset/png_encoder.h"

#include <zlib.h>

#include <cstring>
#include <vector>

#include "flsim/util/error.h"

namespace flsim {
namespace {

void put32(std::string& out, uint32_t v) {
  const char b[4] = {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  out.append(b, 4);
}

// Appends a chunk: length, type, data, CRC of type + data.
void chunk(std::string& out, const char type[4], const uint8_t* data, size_t size) {
  put32(out, uint32_t(size));
  const size_t at = out.size();
  out.append(type, 4);
  if (size) out.append(reinterpret_cast<const char*>(data), size);
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, reinterpret_cast<const Bytef*>(out.data() + at), uInt(4 + size));
  put32(out, uint32_t(crc));
}

// Per-thread encoder state: the zlib stream (~300 KB of tables) and the scanline buffers are
// reused, so encoding an image allocates nothing but its output (fresh large buffers cost page
// faults on every image).
struct EncoderState {
  z_stream z{};
  int level{-1}, strategy{-1};
  std::vector<uint8_t> raw, idat;
  ~EncoderState() {
    if (level >= 0) deflateEnd(&z);
  }
};

}  // namespace

std::string encodeGrayPng(const uint8_t* pixels, int width, int height, int stride, const PngOptions& options) {
  require(width > 0 && height > 0 && stride >= width, "PNG encoding: bad image size");
  thread_local EncoderState st;
  // Filtered scanlines: each row starts with its filter byte (2 = Up: difference to the row
  // above, which suits the fan's smooth range structure; the first row has no row above).
  const size_t row = size_t(width) + 1;
  std::vector<uint8_t>& raw = st.raw;
  raw.resize(row * size_t(height));
  for (int y = 0; y < height; ++y) {
    uint8_t* dst = &raw[row * size_t(y)];
    const uint8_t* src = pixels + size_t(y) * size_t(stride);
    dst[0] = 2;
    if (y == 0) {
      std::memcpy(dst + 1, src, size_t(width));
    } else {
      const uint8_t* up = src - stride;
      for (int x = 0; x < width; ++x) dst[1 + x] = uint8_t(src[x] - up[x]);
    }
  }

  const int strategy = options.fast_strategy ? Z_RLE : Z_DEFAULT_STRATEGY;
  z_stream& z = st.z;
  if (st.level != options.compression_level || st.strategy != strategy) {
    if (st.level >= 0) deflateEnd(&z);
    z = z_stream{};
    st.level = -1;
    if (deflateInit2(&z, options.compression_level, Z_DEFLATED, 15, 8, strategy) != Z_OK)
      throw Error("PNG encoding: zlib initialisation failed");
    st.level = options.compression_level, st.strategy = strategy;
  } else if (deflateReset(&z) != Z_OK) {
    throw Error("PNG encoding: zlib reset failed");
  }
  std::vector<uint8_t>& idat = st.idat;
  idat.resize(deflateBound(&z, uLong(raw.size())));
  z.next_in = raw.data();
  z.avail_in = uInt(raw.size());
  z.next_out = idat.data();
  z.avail_out = uInt(idat.size());
  const int rc = deflate(&z, Z_FINISH);
  const size_t compressed = z.total_out;
  if (rc != Z_STREAM_END) throw Error("PNG encoding: zlib deflate failed");

  std::string out;
  out.reserve(compressed + 64);
  static const char kSignature[8] = {char(0x89), 'P', 'N', 'G', '\r', '\n', char(0x1a), '\n'};
  out.append(kSignature, 8);
  uint8_t ihdr[13];
  const uint32_t w = uint32_t(width), h = uint32_t(height);
  for (int i = 0; i < 4; ++i) ihdr[i] = uint8_t(w >> (24 - 8 * i)), ihdr[4 + i] = uint8_t(h >> (24 - 8 * i));
  ihdr[8] = 8;   // bit depth
  ihdr[9] = 0;   // colour type: grey
  ihdr[10] = 0;  // deflate
  ihdr[11] = 0;  // adaptive filtering (per-row filter bytes)
  ihdr[12] = 0;  // no interlace
  chunk(out, "IHDR", ihdr, sizeof ihdr);
  chunk(out, "IDAT", idat.data(), compressed);
  chunk(out, "IEND", nullptr, 0);
  return out;
}

}  // namespace flsim
