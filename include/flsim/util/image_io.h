#pragma once
// PNG output. Compression settings are explicit because PNG encoding is a large share of a
// dataset image's cost: level 1 with the RLE/filtered strategy is ~3x faster than the default
// for sonar images at a ~10% size cost.
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

namespace flsim {

struct PngOptions {
  int compression_level{1};  // zlib level 0..9
  bool fast_strategy{true};  // Z_RLE instead of the default strategy
};

/// Encodes an 8- or 16-bit, 1- or 3-channel image as PNG bytes.
std::string encodePng(const cv::Mat& image, const PngOptions& options = {});
/// Writes a PNG atomically (temp + rename); throws Error naming the path on failure.
void writePng(const std::filesystem::path& path, const cv::Mat& image, const PngOptions& options = {});
/// Reads an image unchanged (8/16 bit, any channels); throws Error naming the path.
cv::Mat readImage(const std::filesystem::path& path);

}  // namespace flsim
