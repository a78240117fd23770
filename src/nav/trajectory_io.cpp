#include "flsim/nav/trajectory_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "flsim/util/error.h"
#include "flsim/util/staged_output.h"

namespace flsim {
namespace {

const char* phaseName(MotionPhase p) {
  switch (p) {
    case MotionPhase::kTurn:
      return "turn";
    case MotionPhase::kTransit:
      return "transit";
    case MotionPhase::kInspect:
      return "inspect";
    case MotionPhase::kHold:
      return "hold";
  }
  return "hold";
}

void append(std::string& out, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void append(std::string& out, const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  out.append(buf, static_cast<size_t>(std::clamp(n, 0, static_cast<int>(sizeof buf) - 1)));
}

// Removes the sign of a zero so files never show "-0.000000" for a value that is exactly 0.
double unsignedZero(double v) {
  return v == 0.0 ? 0.0 : v;
}

// Splits on commas or whitespace runs.
std::vector<std::string> fields(const std::string& line, bool csv) {
  std::vector<std::string> out;
  if (csv) {
    std::stringstream ss(line);
    std::string item;
    while (std::getline(ss, item, ',')) {
      const auto b = item.find_first_not_of(" \t\r");
      const auto e = item.find_last_not_of(" \t\r");
      out.push_back(b == std::string::npos ? std::string() : item.substr(b, e - b + 1));
    }
  } else {
    std::stringstream ss(line);
    std::string item;
    while (ss >> item) out.push_back(item);
  }
  return out;
}

double parseField(const std::string& text, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) throw Error(where + ": '" + text + "' is not a number");
  if (!std::isfinite(v)) throw Error(where + ": value is not finite: " + text);
  return v;
}

}  // namespace

TrajectoryFormat trajectoryFormatFor(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".tum" || ext == ".txt") return TrajectoryFormat::kTum;
  if (ext == ".csv") return TrajectoryFormat::kCsv;
  throw Error(path.string() + ": unknown trajectory format '" + ext + "' (expected .tum, .txt or .csv)");
}

std::string formatTum(const std::vector<StampedPose>& poses) {
  std::string out;
  out.reserve(poses.size() * 96);
  for (const StampedPose& p : poses) {
    const double h = 0.5 * p.pose.yaw;
    append(out, "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.t_s, p.pose.x, p.pose.y, p.z, 0.0, 0.0, std::sin(h),
           std::cos(h));
  }
  return out;
}

std::string formatPoseCsv(const std::vector<StampedPose>& poses) {
  std::string out = "t_s,x_m,y_m,z_m,yaw_rad\n";
  out.reserve(poses.size() * 64);
  for (const StampedPose& p : poses)
    append(out, "%.6f,%.6f,%.6f,%.6f,%.9f\n", p.t_s, p.pose.x, p.pose.y, p.z, wrapAngle(p.pose.yaw));
  return out;
}

std::string formatTrajectoryCsv(const Trajectory& trajectory) {
  std::string out = "t_s,x_m,y_m,z_m,yaw_rad,surge_mps,sway_mps,yaw_rate_rad_s,distance_m,leg,phase\n";
  out.reserve(trajectory.samples.size() * 128);
  for (const TrajectorySample& s : trajectory.samples)
    append(out, "%.6f,%.6f,%.6f,%.6f,%.9f,%.6f,%.6f,%.9f,%.6f,%d,%s\n", s.t_s, s.pose.x, s.pose.y, s.z,
           wrapAngle(s.pose.yaw), unsignedZero(s.velocity_body_mps.x()), unsignedZero(s.velocity_body_mps.y()),
           unsignedZero(s.yaw_rate_rad_s), s.distance_m, s.leg, phaseName(s.phase));
  return out;
}

std::string poseFileBytes(const std::filesystem::path& path, const std::vector<StampedPose>& poses) {
  return trajectoryFormatFor(path) == TrajectoryFormat::kTum ? formatTum(poses) : formatPoseCsv(poses);
}

std::string trajectoryFileBytes(const std::filesystem::path& path, const Trajectory& trajectory) {
  return trajectoryFormatFor(path) == TrajectoryFormat::kTum ? formatTum(toStampedPoses(trajectory))
                                                             : formatTrajectoryCsv(trajectory);
}

void writePoseFile(const std::filesystem::path& path, const std::vector<StampedPose>& poses) {
  writeFileAtomic(path, poseFileBytes(path, poses));
}

void writeTrajectoryFile(const std::filesystem::path& path, const Trajectory& trajectory) {
  writeFileAtomic(path, trajectoryFileBytes(path, trajectory));
}

std::vector<StampedPose> readPoseFile(const std::filesystem::path& path) {
  const TrajectoryFormat format = trajectoryFormatFor(path);
  std::ifstream in(path);
  if (!in) throw Error(path.string() + ": cannot open file");
  std::vector<StampedPose> out;
  std::string line;
  size_t line_no = 0;
  std::map<std::string, size_t> column;
  const bool csv = format == TrajectoryFormat::kCsv;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = path.string() + ": line " + std::to_string(line_no);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (!csv && line[line.find_first_not_of(" \t")] == '#') continue;
    const std::vector<std::string> f = fields(line, csv);
    if (csv && column.empty()) {
      for (size_t i = 0; i < f.size(); ++i) column[f[i]] = i;
      for (const char* key : {"t_s", "x_m", "y_m", "z_m", "yaw_rad"})
        require(column.count(key), where + ": CSV header lacks column '" + key + "'");
      continue;
    }
    StampedPose p;
    if (csv) {
      require(f.size() == column.size(),
              where + ": expected " + std::to_string(column.size()) + " fields, got " + std::to_string(f.size()));
      p.t_s = parseField(f[column["t_s"]], where);
      p.pose.x = parseField(f[column["x_m"]], where);
      p.pose.y = parseField(f[column["y_m"]], where);
      p.z = parseField(f[column["z_m"]], where);
      p.pose.yaw = parseField(f[column["yaw_rad"]], where);
    } else {
      require(f.size() == 8,
              where + ": expected 8 fields (timestamp tx ty tz qx qy qz qw), got " + std::to_string(f.size()));
      double v[8];
      for (int i = 0; i < 8; ++i) v[i] = parseField(f[static_cast<size_t>(i)], where);
      const double qn = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
      require(std::abs(qn - 1.0) < 1e-3, where + ": quaternion is not unit (norm " + formatNumber(qn) + ")");
      p.t_s = v[0];
      p.pose.x = v[1];
      p.pose.y = v[2];
      p.z = v[3];
      // Yaw of the rotation, from the full quaternion (roll and pitch, if any, are dropped).
      const double qx = v[4] / qn, qy = v[5] / qn, qz = v[6] / qn, qw = v[7] / qn;
      p.pose.yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace flsim
