#pragma once
// Turning a MissionResult into what people and programs read: steps.csv, metrics.json, TUM
// trajectories (gt, est, dr), a top-down map and error-versus-distance plots, and fan images with
// the detections drawn. Pure functions of the result (text, JSON, images) plus one writer that
// puts everything into a StagedOutput, so nothing is half-written.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "flsim/mission/mission_run.h"
#include "flsim/nav/plot.h"
#include "flsim/util/staged_output.h"

namespace flsim {

/// One line per sonar frame; header row names every column with its unit (docs/mission.md).
std::string stepsCsv(const MissionResult& result);

/// metrics.json: the run's configuration, MissionMetrics, and the filter and perception
/// parameters that were used.
nlohmann::json metricsJson(const MissionSetup& setup, const MissionResult& result);

/// Top-down map: asset footprints, ground truth (with heading arrows), dead reckoning, the
/// estimate, and the particle snapshots (translucent, one colour each).
Plot missionMapPlot(const MissionSetup& setup, const MissionResult& result);

/// Position error (estimate and dead reckoning) and yaw error against distance travelled, two
/// panels stacked in one BGR image.
cv::Mat missionErrorImage(const MissionResult& result);

/// The frame's fan image (BGR) with the detections (green; false positives, known in
/// simulation, magenta), the boxes the estimate predicts for the assets in view (orange), and a
/// text header (time, errors, recognised and true region).
cv::Mat frameOverlay(const MissionSetup& setup, const FrameView& view);

/// Writes gt.tum, est.tum, dr.tum, steps.csv, metrics.json, map.png and errors.png into `out`
/// (staged; the caller commits).
void writeMissionOutputs(const MissionSetup& setup, const MissionResult& result, StagedOutput& out);
/// The files writeMissionOutputs writes (frames/ aside).
std::vector<std::string> missionOutputNames();

}  // namespace flsim
