#include "flsim/pf/pf_benchmark.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "flsim/labels/place_region.h"
#include "flsim/pf/particle_filter.h"
#include "flsim/pf/particle_init.h"

namespace flsim {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

PfBenchResult benchmarkPfUpdate(const PfModel& model, const Pose2& truth, double z_m, size_t particles, int updates,
                                int rounds) {
  PfBenchResult result;
  result.particles = particles;
  const Isometry3 X_MS = truth.toIsometry(z_m) * model.mount();
  PfObservation obs;
  obs.z_m = z_m;
  for (size_t j = 0; j < model.assets().size(); ++j) {
    const MapAsset& a = model.assets()[j];
    const Obb obb = projectObb(X_MS, a.X_MA, a.footprint_m, model.projection());
    if (obb.in_view) obs.detections.push_back({a.class_id, obb.center, obb.angle});
  }
  // PRec: the region of the first asset within range (as a place recogniser would name it).
  for (size_t j = 0; j < model.assets().size(); ++j) {
    const Vector3 d = model.assets()[j].X_MA.translation() - X_MS.translation();
    if (d.head<2>().norm() <= model.projection().max_range) {
      obs.region_class = regionClassId(j, placeRegion(X_MS.translation(), model.assets()[j].X_MA));
      break;
    }
  }
  result.detections = int(obs.detections.size());
  result.prec = obs.region_class > 0;

  PfState state(1);
  initTracking(state.particles, particles, truth, 2.0, kPi / 20, state.rng);
  const Pose2 still{0.02, 0.0, 0.001};
  // Warm-up: grow every scratch buffer, page in the code.
  for (int k = 0; k < 20; ++k) updateFilter(model, state, still, obs, true);

  // Baseline inputs: the particles' sonar poses, built outside the timed loop.
  std::vector<Isometry3> X_MS_particles(particles);
  for (size_t i = 0; i < particles; ++i) X_MS_particles[i] = state.particles.pose(i).toIsometry(z_m) * model.mount();
  const MapAsset& a0 = model.assets()[0];

  std::vector<double> update_s, project_s;
  double sink = 0.0;
  for (int r = 0; r < rounds; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < updates; ++k) {
      const PfUpdateStats s = updateFilter(model, state, still, obs, true);
      sink += s.ess;
    }
    auto t1 = std::chrono::steady_clock::now();
    for (int k = 0; k < updates; ++k)
      for (size_t i = 0; i < particles; ++i) {
        const Obb o = projectObb(X_MS_particles[i], a0.X_MA, a0.footprint_m, model.projection());
        sink += o.center.x() + (o.in_view ? o.angle : 0.0);
      }
    auto t2 = std::chrono::steady_clock::now();
    update_s.push_back(std::chrono::duration<double>(t1 - t0).count() / updates);
    project_s.push_back(std::chrono::duration<double>(t2 - t1).count() / updates);
  }
  result.update_us = median(update_s) * 1e6;
  result.projectobb_only_us = median(project_s) * 1e6;
  result.checksum = sink;
  return result;
}

}  // namespace flsim
