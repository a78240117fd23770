#pragma once
// Preview images: a dataset image with its labels drawn so a person can check them by looking.
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "flsim/dataset/dataset_config.h"

namespace flsim {

/// Draws the labels of one image (its metadata.jsonl line) on its 8-bit fan image, enlarged
/// `scale` times: the written OBB thick and green, the other OBB thin and orange, visible assets
/// whose box was clipped away thin and red, class names beside the boxes, and a header with the
/// file, the place-region class and a legend; range ticks along the boresight when
/// `max_range_m` > 0. Returns a BGR image.
cv::Mat drawLabelPreview(const cv::Mat& fan, const nlohmann::json& meta, ObbSource written, int scale = 2,
                         double max_range_m = 0.0);

}  // namespace flsim
