#pragma once
// The two observation models of the paper, in the log domain:
//   SAD (Algorithm 1, Eq. 5-6): for each detected OBB (class, centre c~, angle d~), the asset of
//     that class is projected for every particle (projectObb's formulas, X_MS = X_MB * X_BS
//     with z from the depth sensor) and logw -= eta |c^ - c~|^2 + |sin(d^ - d~)|. |sin| has
//     period pi, so an asset seen from the mirrored pose (rotated by pi about the asset) scores
//     the same: both symmetric solutions survive. A class shared by several assets is
//     associated per particle with the asset that explains the detection best (the minimum
//     distance over the candidates, i.e. the maximum likelihood). Detections of a class no map
//     asset has are ignored.
//   PRec (Algorithm 2): particles whose sonar lies in the recognised region get
//     logw += log(alpha).
#include <limits>
#include <vector>

#include "flsim/pf/particle_set.h"
#include "flsim/pf/pf_model.h"
#include "flsim/sonar/projection.h"

namespace flsim {

/// One detected oriented box, as the filter consumes it.
struct ObbMeasurement {
  int class_id{0};              // detector class
  Vector2 center_px{0.0, 0.0};  // [px] (u, v) in the fan image
  double angle_rad{0.0};        // [rad] box direction (any value; only mod pi matters)
};

/// The SAD distance of a particle whose projection of the asset falls outside the fan:
/// eta d_edge^2 + 1, with d_edge [px] the distance from the detection centre to the fan
/// boundary (exact for the two straight side edges; along the detection's bearing for the R_min
/// and R_max arcs): the closest an out-of-view prediction can be, with the worst angle term, so
/// out-of-view particles are never rewarded over in-view ones that explain the detection.
/// Computed once per detection.
double sadOutOfViewDistance(const ProjectionModel& projection, const ObbMeasurement& detection, double eta);

/// Reference SAD distance of one predicted OBB (from projectObb) against a detection; the fast
/// particle loop equals it to ~1e-12.
/// `cap` is SadParams::cap() (+inf: the paper's distance).
double sadDistance(const Obb& predicted, const ObbMeasurement& detection, double eta, double out_of_view_distance,
                   double cap = std::numeric_limits<double>::infinity());

/// Per-call scratch of the observation loops (grown once, then reused without allocation).
struct ObservationScratch {
  std::vector<double> cos_yaw, sin_yaw, best;
  /// Caches cos and sin of every particle's yaw (one pass shared by all detections and PRec).
  void prepare(const ParticleSet& particles);
};

/// SAD update with every detection. `z_m` is the vehicle's map z (from the depth sensor).
/// Returns the number of detections used (those whose class has at least one map asset).
int observeSad(const PfModel& model, const std::vector<ObbMeasurement>& detections, double z_m, ParticleSet& particles,
               ObservationScratch& scratch);

/// observeSad that also reports, for each used detection j in order, how well the cloud
/// explained it: log(sum_i w_i exp(-dist_ij) / sum_i w_i), w the weights before detection j
/// (after the detections before it: sequential Bayes). 0 = every particle predicts the box
/// exactly; the true pose under the default detector noise gives about log 0.9. Two more passes
/// per detection than observeSad (sensor resetting uses it). Same weights as observeSad to ~1e-15.
int observeSadExplained(const PfModel& model, const std::vector<ObbMeasurement>& detections, double z_m,
                        ParticleSet& particles, ObservationScratch& scratch, std::vector<double>& log_explained);
/// PRec update with region class `region_class` (regionClassId, 0 = none: no change). Throws
/// Error for a class naming an asset the map lacks. Returns true when weights changed.
bool observePrec(const PfModel& model, int region_class, ParticleSet& particles, ObservationScratch& scratch);

/// Both, sharing one trigonometry pass (what PfFilter::update calls). `region_class` < 0 or 0
/// skips PRec; an empty detection list skips SAD. Returns the number of detections used.
int observe(const PfModel& model, const std::vector<ObbMeasurement>& detections, double z_m, int region_class,
            ParticleSet& particles, ObservationScratch& scratch, bool* prec_applied = nullptr);

/// True when a vehicle at (x, y, yaw) has its sonar in region (asset, region) within the sonar
/// range: the membership test of PRec (same rule as labels::inRegion on the sonar position).
bool particleInRegion(const PfModel& model, double x, double y, double yaw, int region_class);

}  // namespace flsim
