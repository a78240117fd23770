#pragma once
// projectObb specialised for the filter: the sonar pose is X_MS = X_MB(x, y, z, yaw) * X_BS
// with roll = pitch = 0, so X_SA = X_MS^-1 X_MA needs one planar rotation per particle, and the
// SAD distance needs only the centre and the image direction of the asset's x axis, not the
// angle itself (|sin(a - b)| comes from the direction vector, no atan2) nor the size or
// corners. Same formulas as projection.cpp (tested against projectObb to 1e-9); inline and
// branch-free so the particle loop vectorises.
#include <cmath>

#include "flsim/pf/pf_model.h"

namespace flsim {

/// The projection of one asset for one particle.
struct Se2Projection {
  double u, v;    // [px] OBB centre (projection of the asset origin)
  double du, dv;  // [px/m] image direction of the asset's x axis (not normalised)
  bool in_view;   // origin within [R_min, R_max] and |azimuth| <= FoV/2 (projectObb's in_view)
};

/// The projection of asset `a` for a vehicle at (x, y, z) with yaw given by (c, s) = (cos, sin).
/// A vehicle directly above or below the asset origin (horizontal distance < 1e-9 m in S) is
/// out of view (the azimuth is undefined there).
inline Se2Projection projectAssetSe2(const ProjectionModel& pm, const Se2Mount& m, const Se2Asset& a, double x,
                                     double y, double z, double c, double s) {
  // Asset origin in B: R_MB^T (p_A - t_MB); then in S: R_SB (p_B - t_BS) = R_SB p_B - k.
  const double dx = a.px - x, dy = a.py - y, dz = a.pz - z;
  const double bx = c * dx + s * dy, by = c * dy - s * dx, bz = dz;
  const double px = m.r[0] * bx + m.r[1] * by + m.r[2] * bz - m.k[0];
  const double py = m.r[3] * bx + m.r[4] * by + m.r[5] * bz - m.k[1];
  const double pz = m.r[6] * bx + m.r[7] * by + m.r[8] * bz - m.k[2];
  // Asset x axis in S: R_SB R_MB^T e_A.
  const double ebx = c * a.ex + s * a.ey, eby = c * a.ey - s * a.ex, ebz = a.ez;
  const double ax = m.r[0] * ebx + m.r[1] * eby + m.r[2] * ebz;
  const double ay = m.r[3] * ebx + m.r[4] * eby + m.r[5] * ebz;
  const double az = m.r[6] * ebx + m.r[7] * eby + m.r[8] * ebz;
  // u = W/2 - beta_u y g, v = beta_v (R_max - x g), g = R / rho (projection.cpp).
  const double rho2 = px * px + py * py;
  const bool ok = rho2 > 1e-18;
  const double rho = std::sqrt(ok ? rho2 : 1.0);
  const double R = std::sqrt(rho2 + pz * pz);
  const double inv_rho = 1.0 / rho;
  const double g = R * inv_rho;
  Se2Projection out;
  out.u = 0.5 * pm.width - pm.beta_u * py * g;
  out.v = pm.beta_v * (pm.max_range - px * g);
  // Directional derivative of g along a: (p.a) / (R rho) - R (x ax + y ay) / rho^3.
  const double inv_R = 1.0 / (R > 0.0 ? R : 1.0);
  const double dga = (px * ax + py * ay + pz * az) * inv_R * inv_rho - (px * ax + py * ay) * g * inv_rho * inv_rho;
  out.du = -pm.beta_u * (py * dga + g * ay);
  out.dv = -pm.beta_v * (px * dga + g * ax);
  // |azimuth| <= half FoV  <=>  x >= rho cos(half FoV).
  // (Bitwise &: short-circuit && would put branches in the particle loop.)
  out.in_view = ok & (R >= pm.min_range) & (R <= pm.max_range) & (px >= rho * m.cos_half_fov);
  return out;
}

}  // namespace flsim
