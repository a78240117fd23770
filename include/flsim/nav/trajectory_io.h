#pragma once
// Trajectory files. TUM ("timestamp tx ty tz qx qy qz qw", space separated, as read by evo and
// the TUM RGB-D tools; SE(2): q = (0, 0, sin(yaw/2), cos(yaw/2))) or CSV with a header row,
// chosen by extension. Writes are atomic (temp file + rename).
#include <filesystem>
#include <string>
#include <vector>

#include "flsim/nav/stamped_pose.h"
#include "flsim/nav/trajectory.h"

namespace flsim {

enum class TrajectoryFormat { kTum, kCsv };

/// Format for a path: ".tum" or ".txt" -> kTum, ".csv" -> kCsv (case-insensitive); throws
/// Error naming the path for any other extension.
TrajectoryFormat trajectoryFormatFor(const std::filesystem::path& path);

/// TUM text: one line per pose, "%.6f" time and position, "%.9f" quaternion, no header.
std::string formatTum(const std::vector<StampedPose>& poses);
/// CSV text with header "t_s,x_m,y_m,z_m,yaw_rad" (yaw wrapped to [-pi, pi)).
std::string formatPoseCsv(const std::vector<StampedPose>& poses);
/// CSV text of a ground truth with every field: "t_s,x_m,y_m,z_m,yaw_rad,surge_mps,sway_mps,
/// yaw_rate_rad_s,distance_m,leg,phase" (phase: turn, transit, inspect, hold).
std::string formatTrajectoryCsv(const Trajectory& trajectory);

/// What writePoseFile and writeTrajectoryFile write to `path` (its format from its extension).
std::string poseFileBytes(const std::filesystem::path& path, const std::vector<StampedPose>& poses);
std::string trajectoryFileBytes(const std::filesystem::path& path, const Trajectory& trajectory);
/// Writes poses as TUM or CSV by extension, atomically; throws Error naming the path.
void writePoseFile(const std::filesystem::path& path, const std::vector<StampedPose>& poses);
/// Writes a ground truth: TUM (poses) or the full CSV, by extension, atomically.
void writeTrajectoryFile(const std::filesystem::path& path, const Trajectory& trajectory);

/// Reads a TUM file (comment lines '#' skipped) or a CSV file with at least the columns
/// t_s, x_m, y_m, z_m, yaw_rad (any order). Throws Error naming the file and line.
std::vector<StampedPose> readPoseFile(const std::filesystem::path& path);

}  // namespace flsim
