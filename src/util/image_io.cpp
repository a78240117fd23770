#include "flsim/util/image_io.h"

#include <opencv2/imgcodecs.hpp>

#include "flsim/util/error.h"
#include "flsim/util/staged_output.h"

namespace flsim {

std::string encodePng(const cv::Mat& image, const PngOptions& options) {
  std::vector<int> params{cv::IMWRITE_PNG_COMPRESSION, options.compression_level};
  if (options.fast_strategy) {
    params.push_back(cv::IMWRITE_PNG_STRATEGY);
    params.push_back(cv::IMWRITE_PNG_STRATEGY_RLE);
  }
  std::vector<uchar> buf;
  if (!cv::imencode(".png", image, buf, params)) throw Error("PNG encoding failed");
  return std::string(buf.begin(), buf.end());
}

void writePng(const std::filesystem::path& path, const cv::Mat& image, const PngOptions& options) {
  writeFileAtomic(path, encodePng(image, options));
}

cv::Mat readImage(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path.string() + ": file not found");
  cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (m.empty()) throw Error(path.string() + ": not a readable image");
  return m;
}

}  // namespace flsim
