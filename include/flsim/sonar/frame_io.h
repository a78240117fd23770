#pragma once
// Writing frames and their metadata: PNG images for people, .npy arrays for programs, and the
// JSON shapes (poses, sonar config, OBBs) that render, dataset and mission outputs share.
#include <nlohmann/json.hpp>

#include <string>

#include "flsim/scene/scene.h"
#include "flsim/sonar/renderer.h"
#include "flsim/util/image_io.h"
#include "flsim/util/staged_output.h"

namespace flsim {

/// {x, y, z, roll, pitch, yaw, matrix} with `matrix` the 4 x 4 row-major transform.
nlohmann::json poseJson(const Isometry3& X);
nlohmann::json sonarConfigJson(const SonarConfig& config);
/// {center: [u, v], angle, size: [w, h], corners: [[u, v] x 4]} in pixels.
nlohmann::json obbJson(const Obb& obb);

/// Fan image as an 8-bit cv::Mat (copy).
cv::Mat fanImage(const SonarFrame& f);
/// Polar image for display: rows from far (top) to near, columns from port (left) to starboard.
cv::Mat polarImage(const SonarFrame& f);
/// Fan instance ids as a 16-bit image.
cv::Mat fanInstanceImage(const SonarFrame& f);

/// Number of fan pixels whose strongest return is `instance_id`.
long countInstancePixels(const SonarFrame& f, uint16_t instance_id);

/// Writes fan.png, polar.png, fan_instances.png (16 bit), polar_instances.png (16 bit) and the
/// float/ground-truth arrays polar_intensity.npy, polar_range.npy, polar_instances.npy,
/// fan_range.npy into `out`. The frame must have been rendered with_ranges.
void writeFrameFiles(const SonarFrame& f, StagedOutput& out, const PngOptions& png = {});

/// frame.json content of `flsim render`.
nlohmann::json frameJson(const Scene& scene, const SonarRenderer& renderer, const SonarFrame& f, const Isometry3& X_MB,
                         const Isometry3& X_MS, uint64_t seed);

}  // namespace flsim
