#pragma once
// A pose estimate that never averages distinct modes: the particles are clustered on a grid in
// (x, y, yaw) (EstimateParams), and the estimate is the weighted mean of the heaviest cluster.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "flsim/geometry/pose.h"
#include "flsim/pf/particle_set.h"
#include "flsim/pf/pf_params.h"

namespace flsim {

/// One cluster of particles.
struct PoseMode {
  double weight{0.0};                                   // [-] its share of the total weight, in (0, 1]
  Pose2 mean;                                           // weighted mean (yaw: circular mean, wrapped)
  Eigen::Matrix3d covariance{Eigen::Matrix3d::Zero()};  // of (x [m], y [m], yaw [rad])
  size_t particles{0};
};

/// The estimate: the heaviest mode, and every mode (heaviest first, at most max_modes).
struct PoseEstimate {
  Pose2 pose;
  Eigen::Matrix3d covariance{Eigen::Matrix3d::Zero()};
  std::vector<PoseMode> modes;
  size_t clusters{0};  // clusters found (modes lists the heaviest of them)
};

/// Scratch of estimatePose (grown once).
struct EstimateScratch {
  struct Cluster {
    double w, sx, sy, sc, ss;  // sums of w, w x, w y, w cos(yaw), w sin(yaw)
    size_t n;
    uint32_t root;
  };
  std::vector<std::pair<int64_t, uint32_t>> keyed;  // (cell key, particle), sorted
  std::vector<std::pair<int64_t, uint32_t>> keyed_tmp;
  std::vector<int64_t> cell_key;
  std::vector<uint32_t> cell_begin, parent;
  std::vector<double> w;
  std::vector<Cluster> clusters;        // indexed by root cell, then compacted and sorted
  std::vector<uint32_t> cluster_index;  // root cell -> position in the sorted list
};

/// Clusters the particles and fills `out` (reused: its mode list keeps its capacity).
/// Precondition: N > 0, finite log weights.
void estimatePose(const ParticleSet& particles, const EstimateParams& params, EstimateScratch& scratch,
                  PoseEstimate& out);

}  // namespace flsim
