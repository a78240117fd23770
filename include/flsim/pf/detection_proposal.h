#pragma once
// Poses sampled from a detection: the inverse of projectObb's centre and angle. A detected box
// (centre (u, v), angle d) of asset j, seen from a level vehicle at map height z, fixes the
// vehicle pose up to the half-turn ambiguity of the box angle:
//   1. (u, v) -> (R, theta) (pixelToPolar); the elevation phi is the one that puts the point at
//      the asset origin's map height: R (a cos phi + b sin phi) = z_A - z - t_BS.z with
//      (a, b) the sonar-to-map z row, closed form, the root nearer the sonar axis;
//   2. p_B = R_BS p_S(R, theta, phi) + t_BS, the asset origin in the body frame;
//   3. the yaw psi makes the image direction of the asset's x axis, G R_z(-psi) e_A with
//      G = J(p_S) R_BS^T, parallel to (cos d, sin d): A cos psi + B sin psi + C = 0, two roots
//      (exactly pi apart for a level asset: the pose and its mirrored twin);
//   4. (x, y) = p_A - R_z(psi) p_B.
// The sensor-resetting injection of the filter (SensorResetParams) draws its new particles
// from this inverse with the detection perturbed by the proposal noise.
#include "flsim/geometry/pose.h"
#include "flsim/pf/observation.h"
#include "flsim/pf/pf_model.h"
#include "flsim/pf/pf_rng.h"

namespace flsim {

/// The vehicle pose (x, y, yaw) at map height `z_m` from which asset `asset` of the model
/// projects to `center_px` with box angle `angle_rad` (mod pi). `root` in {0, 1} picks one of
/// the two solutions of step 3 (for a level asset, the other is the pose rotated by pi about the
/// asset). Returns false when no pose explains the box: the centre is outside the fan, or no
/// elevation / yaw satisfies the equations (then the nearest is not returned either).
bool poseFromDetection(const PfModel& model, int asset, const Vector2& center_px, double angle_rad, double z_m,
                       int root, Pose2& out);

/// Sensor-resetting injection: each particle is replaced, with probability `fraction` (keyed per
/// particle), by a pose drawn from the detections: one of `detections` whose class has map
/// assets and one asset of that class uniformly, its centre and angle perturbed by the
/// proposal noise of params().sensor_reset, a uniform root. A draw no pose explains (the noisy
/// centre left the fan) leaves the particle as it was. Log weights are not touched. Returns the
/// number of particles replaced.
size_t injectFromDetections(const PfModel& model, const std::vector<ObbMeasurement>& detections, double z_m,
                            double fraction, ParticleSet& particles, PfRng& rng);

}  // namespace flsim
