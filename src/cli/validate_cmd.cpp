#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "flsim/sonar/sonar_config_yaml.h"
#include "flsim/sonar/validate_projection.h"
#include "flsim/util/error.h"
#include "flsim/util/staged_output.h"

namespace flsim::cli {
namespace {

// What was not measured (NaN: a target not seen, or a summary of none) is null in the report.
nlohmann::json numberOrNull(double x) {
  return std::isnan(x) ? nlohmann::json() : nlohmann::json(x);
}

struct ValidateArgs {
  std::string sonar, json;
  double max_median_px{0.5}, max_px{1.5};
  ProjectionValidationOptions options;
};

void addValidateProjectionCommand(CLI::App& app) {
  auto a = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand("validate-projection",
                                     "render point-like targets across the fan and compare with the projection model");
  cmd->add_option("--sonar", a->sonar, "sonar YAML file (default: Tritech Gemini 720i)");
  cmd->add_option("--json", a->json, "write per-target results and the summary to this file");
  cmd->add_option("--max-median-px", a->max_median_px, "tolerance on the median error [px]");
  cmd->add_option("--max-px", a->max_px, "tolerance on the largest error [px]");
  cmd->add_option("--ranges", a->options.ranges, "targets along range")->check(CLI::Range(1, 100));
  cmd->add_option("--azimuths", a->options.azimuths, "targets across the fan")->check(CLI::Range(1, 100));
  cmd->add_option("--target-radius-m", a->options.sphere_radius_m, "radius of the spherical targets [m]");
  cmd->callback([a] {
    for (const auto& [flag, px] : {std::pair{"--max-median-px", a->max_median_px}, std::pair{"--max-px", a->max_px}})
      require(std::isfinite(px) && px > 0.0,
              std::string(flag) + ": must be a number of pixels > 0, got " + formatNumber(px));
    require(std::isfinite(a->options.sphere_radius_m) && a->options.sphere_radius_m > 0.0,
            "--target-radius-m: must be a number of metres > 0, got " + formatNumber(a->options.sphere_radius_m));
    if (!a->json.empty()) checkDestination(a->json, "--json");
    const SonarConfig config = a->sonar.empty() ? SonarConfig{} : loadSonarConfig(a->sonar);
    const ProjectionValidation r = validateProjection(config, a->options);
    std::printf("%8s %8s %9s %9s %9s %9s %7s %6s\n", "R_m", "az_deg", "exp_u", "exp_v", "meas_u", "meas_v", "err_px",
                "px");
    nlohmann::json targets = nlohmann::json::array();
    for (const auto& t : r.targets) {
      std::printf("%8.3f %8.2f %9.2f %9.2f %9.2f %9.2f %7.3f %6ld\n", t.range_m, radToDeg(t.azimuth_rad),
                  t.expected_px.x(), t.expected_px.y(), t.measured_px.x(), t.measured_px.y(), t.error_px, t.pixels);
      // A target not seen has no measured pixel and no error: null, not a made-up number.
      targets.push_back(
          {{"range_m", t.range_m},
           {"azimuth_rad", t.azimuth_rad},
           {"expected_px", {t.expected_px.x(), t.expected_px.y()}},
           {"measured_px", t.seen() ? nlohmann::json{t.measured_px.x(), t.measured_px.y()} : nlohmann::json()},
           {"error_px", numberOrNull(t.error_px)},
           {"pixels", t.pixels}});
    }
    const bool pass = r.missed == 0 && r.median_error_px <= a->max_median_px && r.max_error_px <= a->max_px;
    std::printf("targets %zu  missed %ld  median %.3f px  max %.3f px  -> %s (tolerance median %.2f, max %.2f)\n",
                r.targets.size(), r.missed, r.median_error_px, r.max_error_px, pass ? "PASS" : "FAIL", a->max_median_px,
                a->max_px);
    if (!a->json.empty()) {
      const nlohmann::json j = {{"targets", targets},
                                {"summary",
                                 {{"count", r.targets.size()},
                                  {"missed", r.missed},
                                  {"median_error_px", numberOrNull(r.median_error_px)},
                                  {"max_error_px", numberOrNull(r.max_error_px)},
                                  {"tolerance_median_px", a->max_median_px},
                                  {"tolerance_max_px", a->max_px},
                                  {"pass", pass}}}};
      writeFileAtomic(a->json, j.dump(2) + "\n");
    }
    if (r.missed > 0)
      throw Error("validate-projection: " + std::to_string(r.missed) + " of " + std::to_string(r.targets.size()) +
                  " targets gave no echo near where the projection puts them");
    if (!pass) throw Error("validate-projection: errors above tolerance");
  });
}
const CommandRegistrar kRegistrar{20, addValidateProjectionCommand};

}  // namespace

}  // namespace flsim::cli
