#include "flsim/eval/eval_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "flsim/nav/plot.h"
#include "flsim/util/image_io.h"

using nlohmann::json;

namespace flsim {
namespace {

std::string fmt(const char* f, double v) {
  char b[96];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string pct(double rate) {
  return fmt("%.0f %%", 100.0 * rate);
}

json opt(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

// Linear-interpolated quantile of sorted values, q in [0, 1].
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const double x = q * double(sorted.size() - 1);
  const size_t i = size_t(std::floor(x));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (x - double(i)) * (sorted[i + 1] - sorted[i]);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return quantile(v, 0.5);
}

bool hasMode(const EvalPlan& p, RunMode m) {
  return std::find(p.modes.begin(), p.modes.end(), m) != p.modes.end();
}
// The figures' file names, as written and as report.md links them.
std::string trackingFigureName(const EvalPlan& p, size_t mission) {
  return evalMissionName(p.missions[mission]) + "_tracking.png";
}

std::string exampleFigureName(const EvalPlan& p, size_t mission, bool failed) {
  return evalMissionName(p.missions[mission]) + (failed ? "_localization_failed.png" : "_localization.png");
}

bool hasMethod(const EvalPlan& p, EvalMethod m) {
  return std::find(p.methods.begin(), p.methods.end(), m) != p.methods.end();
}
long missionIndex(const EvalPlan& p, int number) {
  for (size_t m = 0; m < p.missions.size(); ++m)
    if (p.missions[m] == number) return long(m);
  return -1;
}

std::string sweepValueText(SweepParameter p, double v) {
  return p == SweepParameter::kParticles ? fmt("%.0f", v) : fmt("%g", v);
}

// "3/10 (30 %)"
std::string rateText(const CellSummary& c) {
  return std::to_string(c.successes) + "/" + std::to_string(c.runs) + " (" + pct(c.success_rate) + ")";
}

std::string accuracyText(const CellSummary& c) {
  if (!c.accuracy_mean_m) return "-";
  return fmt("%.2f", *c.accuracy_mean_m) + " ± " + fmt("%.2f", *c.accuracy_std_m);
}

json cellJson(const CellSummary& c) {
  json failures = json::object();
  for (const auto& [k, n] : c.failures) failures[k] = n;
  return {{"runs", c.runs},
          {"successes", c.successes},
          {"success_rate", c.success_rate},
          {"success_rate_ci95", {c.success_ci95_low, c.success_ci95_high}},
          {"accuracy_mean_m", opt(c.accuracy_mean_m)},
          {"accuracy_std_m", opt(c.accuracy_std_m)},
          {"convergence_distance_mean_m", opt(c.convergence_mean_m)},
          {"convergence_distance_median_m", opt(c.convergence_median_m)},
          {"convergence_distance_max_m", opt(c.convergence_max_m)},
          {"position_error_min_m", c.position_error_min_m},
          {"position_error_max_m", c.position_error_max_m},
          {"position_error_mean_m", c.position_error_mean_m},
          {"yaw_error_min_rad", c.yaw_error_min_rad},
          {"yaw_error_max_rad", c.yaw_error_max_rad},
          {"yaw_error_mean_rad", c.yaw_error_mean_rad},
          {"final_position_error_median_m", c.final_position_error_median_m},
          {"failures", failures}};
}

// Mean success rate over the plan's missions of one sweep point and method.
double sweepMeanRate(const EvalResults& r, EvalMethod method, SweepParameter p, size_t v) {
  double sum = 0.0;
  for (size_t m = 0; m < r.plan.missions.size(); ++m)
    sum += summarizeCell(r, r.plan.sweep.mode, method, m, int(p), v)->success_rate;
  return sum / double(r.plan.missions.size());
}

// Where the method breaks along parameter p: walking from the easy end to the hard end (larger
// noise, misses, confusion; fewer particles), the first value with a mean success rate < 50 %.
std::string breakSentence(const EvalResults& r, EvalMethod method, SweepParameter p) {
  const std::vector<double>& values = r.plan.sweep.values(p);
  std::vector<size_t> order(values.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  const bool fewer_is_harder = p == SweepParameter::kParticles;
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return fewer_is_harder ? values[a] > values[b] : values[a] < values[b]; });
  std::string rates;
  long broke = -1;
  for (size_t i : order) {
    const double rate = sweepMeanRate(r, method, p, i);
    if (!rates.empty()) rates += ", ";
    rates += pct(rate) + " at " + sweepValueText(p, values[i]);
    if (broke < 0 && rate < 0.5) broke = long(i);
  }
  std::string s = std::string(evalMethodName(method)) + " (mean over missions: " + rates + "): ";
  if (broke < 0)
    s += "stays at or above 50 % over the whole swept range.";
  else if (size_t(broke) == order.front())
    s += "below 50 % already at the easiest value.";
  else
    s += "falls below 50 % at " + sweepValueText(p, values[size_t(broke)]) + ".";
  return s;
}

}  // namespace

std::pair<double, double> wilsonInterval95(size_t successes, size_t runs) {
  if (runs == 0) return {0.0, 1.0};
  const double z = 1.959963984540054, n = double(runs), p = double(successes) / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::optional<PaperCell> paperTableI(EvalMethod method, int mission) {
  // ../shared/ANCHORS.md, Table I of the paper.
  static const PaperCell kSad[3] = {{0.9, 0.49, 0.69}, {0.8, 0.73, 0.75}, {0.5, 4.95, 4.84}};
  static const PaperCell kPrec[3] = {{1.0, 0.18, 0.02}, {1.0, 0.24, 0.004}, {1.0, 0.34, 0.023}};
  if (mission < 1 || mission > 3 || methodResets(method)) return std::nullopt;
  return method == EvalMethod::kSad ? kSad[mission - 1] : kPrec[mission - 1];
}

std::optional<CellSummary> summarizeCell(const EvalResults& r, RunMode mode, EvalMethod method, size_t mission,
                                         int sweep_parameter, size_t sweep_value) {
  CellSummary c;
  std::vector<double> tail, conv, finals;
  double pos_sum = 0.0, yaw_sum = 0.0;
  size_t samples = 0;
  bool first = true;
  for (const RunOutcome& o : r.outcomes) {
    const EvalJob& j = r.plan.jobs[o.job];
    if (j.mode != mode || j.method != method || j.mission != mission || j.sweep_parameter != sweep_parameter ||
        (sweep_parameter >= 0 && j.sweep_value != sweep_value))
      continue;
    const RunScores& s = o.scores;
    ++c.runs;
    finals.push_back(o.final_position_error_m);
    if (s.success) {
      ++c.successes;
      conv.push_back(s.convergence_distance_m);
      for (size_t i = size_t(s.convergence_sample); i < s.position_error_m.size(); ++i)
        tail.push_back(s.position_error_m[i]);
    } else {
      ++c.failures[o.failure];
    }
    for (size_t i = 0; i < s.position_error_m.size(); ++i) {
      const double e = s.position_error_m[i], y = s.yaw_error_rad[i];
      if (first) {
        c.position_error_min_m = c.position_error_max_m = e;
        c.yaw_error_min_rad = c.yaw_error_max_rad = y;
        first = false;
      }
      c.position_error_min_m = std::min(c.position_error_min_m, e);
      c.position_error_max_m = std::max(c.position_error_max_m, e);
      c.yaw_error_min_rad = std::min(c.yaw_error_min_rad, y);
      c.yaw_error_max_rad = std::max(c.yaw_error_max_rad, y);
      pos_sum += e;
      yaw_sum += y;
      ++samples;
    }
  }
  if (c.runs == 0) return std::nullopt;
  c.success_rate = double(c.successes) / double(c.runs);
  std::tie(c.success_ci95_low, c.success_ci95_high) = wilsonInterval95(c.successes, c.runs);
  if (samples) c.position_error_mean_m = pos_sum / double(samples), c.yaw_error_mean_rad = yaw_sum / double(samples);
  c.final_position_error_median_m = median(finals);
  if (!conv.empty()) {
    double sum = 0.0;
    for (double v : conv) sum += v;
    c.convergence_mean_m = sum / double(conv.size());
    c.convergence_median_m = median(conv);
    c.convergence_max_m = *std::max_element(conv.begin(), conv.end());
  }
  if (sweep_parameter >= 0) {
    // Sweep runs keep no samples: accuracy from the per-run figures (mean of means; pooled std
    // is not available).
    double sum = 0.0;
    size_t n = 0;
    for (const RunOutcome& o : r.outcomes) {
      const EvalJob& j = r.plan.jobs[o.job];
      if (j.mode == mode && j.method == method && j.mission == mission && j.sweep_parameter == sweep_parameter &&
          j.sweep_value == sweep_value && o.scores.success)
        sum += o.scores.accuracy_mean_m, ++n;
    }
    if (n) c.accuracy_mean_m = sum / double(n);
  } else if (!tail.empty()) {
    double sum = 0.0, var = 0.0;
    for (double v : tail) sum += v;
    const double mean = sum / double(tail.size());
    for (double v : tail) var += (v - mean) * (v - mean);
    c.accuracy_mean_m = mean;
    c.accuracy_std_m = std::sqrt(var / double(tail.size()));
  }
  return c;
}

namespace {

// The expected science for one pair of methods (PF-SAD, PF-SAD+PRec with the same
// filter): PF-SAD about half on mission 3, PF-SAD+PRec every run.
void pairFindings(const EvalResults& r, EvalMethod sad_method, EvalMethod prec_method, std::vector<std::string>& out) {
  const EvalPlan& p = r.plan;
  if (!hasMethod(p, sad_method) || !hasMethod(p, prec_method)) return;
  const std::string sad_name = evalMethodName(sad_method), prec_name = evalMethodName(prec_method);
  const long m3 = missionIndex(p, 3);
  if (m3 >= 0) {
    const CellSummary sad = *summarizeCell(r, RunMode::kLocalization, sad_method, size_t(m3));
    const bool half = sad.success_rate >= 0.3 && sad.success_rate <= 0.7;
    const bool paper_inside = sad.success_ci95_low <= 0.5 && 0.5 <= sad.success_ci95_high;
    std::string s = "Mission 3, " + sad_name + ": " + rateText(sad) + " successful localizations (95 % interval " +
                    fmt("%.0f", 100 * sad.success_ci95_low) + "-" + fmt("%.0f", 100 * sad.success_ci95_high) +
                    " %; paper 50 %, " + (paper_inside ? "inside" : "outside") + " it); expected about half: " +
                    (half ? "yes." : (sad.success_rate < 0.3 ? "no, fewer." : "no, more."));
    size_t failed = sad.runs - sad.successes;
    if (failed > 0) {
      s += " Its " + std::to_string(failed) + " failed runs ended:";
      bool comma = false;
      for (const auto& [k, n] : sad.failures) {
        s += std::string(comma ? "," : "") + " " + std::to_string(n) + " " + k;
        comma = true;
      }
      s += ".";
    }
    out.push_back(s);
  }
  size_t all = 0, cells = 0;
  std::string list;
  for (size_t m = 0; m < p.missions.size(); ++m) {
    const CellSummary c = *summarizeCell(r, RunMode::kLocalization, prec_method, m);
    ++cells;
    all += c.successes == c.runs;
    if (!list.empty()) list += ", ";
    list += evalMissionName(p.missions[m]) + " " + rateText(c);
  }
  out.push_back(prec_name + ": " + list + "; expected success in all runs: " +
                (all == cells ? "yes."
                              : "no, in " + std::to_string(cells - all) + " of " + std::to_string(cells) +
                                    " missions some runs failed."));
}

}  // namespace

std::vector<std::string> expectedScienceFindings(const EvalResults& r) {
  std::vector<std::string> out;
  const EvalPlan& p = r.plan;
  if (!hasMode(p, RunMode::kLocalization)) return out;
  pairFindings(r, EvalMethod::kSad, EvalMethod::kSadPrec, out);
  pairFindings(r, EvalMethod::kSadSr, EvalMethod::kSadPrecSr, out);
  // What flsim's filter additions change, method by method (paired runs: same seeds).
  for (EvalMethod sr : {EvalMethod::kSadSr, EvalMethod::kSadPrecSr}) {
    const EvalMethod base = paperMethod(sr);
    if (!hasMethod(p, sr) || !hasMethod(p, base)) continue;
    std::string list;
    for (size_t m = 0; m < p.missions.size(); ++m) {
      const CellSummary a = *summarizeCell(r, RunMode::kLocalization, base, m);
      const CellSummary b = *summarizeCell(r, RunMode::kLocalization, sr, m);
      if (!list.empty()) list += ", ";
      list += evalMissionName(p.missions[m]) + " " + pct(a.success_rate) + " -> " + pct(b.success_rate);
    }
    out.push_back(std::string(evalMethodName(sr)) + " against " + evalMethodName(base) +
                  " on the same seeds (sensor resetting from the detections, SAD outlier cap): " + list + ".");
  }
  // Why runs failed: how many ended on a rigid rotation about an asset (the SAD ambiguity).
  for (EvalMethod method : p.methods) {
    size_t failed = 0, rotations = 0, twins = 0, near = 0;
    for (size_t m = 0; m < p.missions.size(); ++m) {
      const CellSummary c = *summarizeCell(r, RunMode::kLocalization, method, m);
      for (const auto& [k, n] : c.failures) {
        failed += n;
        if (k == "mirrored twin") twins += n;
        if (k == "mirrored twin" || k.rfind("rotated about", 0) == 0) rotations += n;
        if (k == "near miss" || k == "yaw only") near += n;
      }
    }
    if (failed == 0) continue;
    std::string t = std::string(evalMethodName(method)) + ": of its " + std::to_string(failed) +
                    " failed localizations, " + std::to_string(rotations) +
                    " ended on a rigid rotation of the true pose "
                    "about an asset (" +
                    std::to_string(twins) + " of them the mirrored twin), " + std::to_string(near) +
                    " near the truth but outside the bound at the end, " + std::to_string(failed - rotations - near) +
                    " elsewhere.";
    if (2 * rotations > failed)
      t += " Most failures are the ambiguity SAD leaves (a box pins the asset's centre, not the side it is seen "
           "from)" +
           std::string(methodObservations(method) == ObservationSet::kSadPrec ? ", which PRec did not always resolve."
                                                                              : ".");
    out.push_back(t);
  }
  // Does PRec help where SAD is ambiguous?
  for (const auto& [sad_m, prec_m] :
       {std::pair{EvalMethod::kSad, EvalMethod::kSadPrec}, std::pair{EvalMethod::kSadSr, EvalMethod::kSadPrecSr}}) {
    if (!hasMethod(p, sad_m) || !hasMethod(p, prec_m)) continue;
    for (size_t m = 0; m < p.missions.size(); ++m) {
      const CellSummary a = *summarizeCell(r, RunMode::kLocalization, sad_m, m);
      const CellSummary b = *summarizeCell(r, RunMode::kLocalization, prec_m, m);
      const char* verdict = b.success_rate > a.success_rate    ? "improves on"
                            : b.success_rate == a.success_rate ? "equals"
                                                               : "is worse than";
      out.push_back(evalMissionName(p.missions[m]) + ": " + evalMethodName(prec_m) + " (" + pct(b.success_rate) + ") " +
                    verdict + " " + evalMethodName(sad_m) + " (" + pct(a.success_rate) + ").");
    }
  }
  return out;
}

json resultsJson(const EvalResults& r) {
  const EvalPlan& p = r.plan;
  json j;
  for (RunMode mode : p.modes)
    for (EvalMethod method : p.methods)
      for (size_t m = 0; m < p.missions.size(); ++m)
        j[runModeName(mode)][evalMethodName(method)][evalMissionName(p.missions[m])] =
            cellJson(*summarizeCell(r, mode, method, m));
  json paper;
  for (EvalMethod method : {EvalMethod::kSad, EvalMethod::kSadPrec})
    for (int m = 1; m <= 3; ++m) {
      const PaperCell c = *paperTableI(method, m);
      paper["localization"][evalMethodName(method)][evalMissionName(m)] = {{"success_rate", c.success_rate},
                                                                           {"accuracy_mean_m", c.accuracy_mean_m},
                                                                           {"accuracy_std_m", c.accuracy_std_m}};
    }
  paper["tracking"] = {{"position_error_range_m", {0.18, 2.87}}, {"yaw_error_range_rad", {-0.041, 0.034}}};
  j["paper"] = paper;
  if (p.sweep.enabled) {
    json s;
    s["mode"] = runModeName(p.sweep.mode);
    s["runs_per_point"] = p.sweep.runs;
    for (int k = 0; k < kNumSweepParameters; ++k) {
      const SweepParameter sp = SweepParameter(k);
      json q;
      q["values"] = p.sweep.values(sp);
      for (EvalMethod method : p.sweep.methods)
        for (size_t m = 0; m < p.missions.size(); ++m) {
          json rates = json::array(), acc = json::array();
          for (size_t v = 0; v < p.sweep.values(sp).size(); ++v) {
            const CellSummary c = *summarizeCell(r, p.sweep.mode, method, m, k, v);
            rates.push_back(c.success_rate);
            acc.push_back(opt(c.accuracy_mean_m));
          }
          q[evalMethodName(method)][evalMissionName(p.missions[m])] = {{"success_rate", rates},
                                                                       {"accuracy_mean_m", acc}};
        }
      s[sweepParameterName(sp)] = q;
    }
    j["sweep"] = s;
  }
  j["expected_science"] = expectedScienceFindings(r);
  j["plan"] = planJson(p);
  return j;
}

std::string runsCsv(const EvalResults& r) {
  std::string s =
      "job,mode,method,mission,run,sweep_parameter,sweep_value,seed,particles,success,convergence_distance_m,"
      "accuracy_mean_m,accuracy_std_m,final_position_error_m,final_yaw_error_rad,max_position_error_m,"
      "max_abs_yaw_error_rad,samples,failure\n";
  char line[512];
  for (const RunOutcome& o : r.outcomes) {
    const EvalJob& j = r.plan.jobs[o.job];
    const RunScores& c = o.scores;
    std::string param, value;
    if (j.sweep_parameter >= 0) {
      param = sweepParameterName(SweepParameter(j.sweep_parameter));
      value = fmt("%g", r.plan.sweep.values(SweepParameter(j.sweep_parameter))[j.sweep_value]);
    }
    auto num = [](double v, const char* f) { return v < 0 ? std::string() : fmt(f, v); };
    std::snprintf(line, sizeof line, "%zu,%s,%s,%s,%zu,%s,%s,%llu,%zu,%d,%s,%s,%s,%.4f,%.6f,%.4f,%.6f,%zu,%s\n", o.job,
                  runModeName(j.mode), evalMethodName(j.method), evalMissionName(r.plan.missions[j.mission]).c_str(),
                  j.run, param.c_str(), value.c_str(), static_cast<unsigned long long>(o.seed), o.particles,
                  int(c.success), num(c.convergence_distance_m, "%.1f").c_str(), num(c.accuracy_mean_m, "%.4f").c_str(),
                  num(c.accuracy_std_m, "%.4f").c_str(), o.final_position_error_m, o.final_yaw_error_rad,
                  o.max_position_error_m, o.max_abs_yaw_error_rad, c.distance_m.size(), o.failure.c_str());
    s += line;
  }
  return s;
}

std::string samplesCsv(const EvalResults& r) {
  std::string s = "mode,method,mission,run,distance_m,position_error_m,yaw_error_rad\n";
  char line[256];
  for (const RunOutcome& o : r.outcomes) {
    const EvalJob& j = r.plan.jobs[o.job];
    if (j.sweep_parameter >= 0) continue;
    const RunScores& c = o.scores;
    for (size_t i = 0; i < c.distance_m.size(); ++i) {
      std::snprintf(line, sizeof line, "%s,%s,%s,%zu,%.1f,%.4f,%.6f\n", runModeName(j.mode), evalMethodName(j.method),
                    evalMissionName(r.plan.missions[j.mission]).c_str(), j.run, c.distance_m[i], c.position_error_m[i],
                    c.yaw_error_rad[i]);
      s += line;
    }
  }
  return s;
}

cv::Mat trackingErrorImage(const EvalResults& r, size_t mission) {
  const EvalPlan& p = r.plan;
  if (!hasMode(p, RunMode::kTracking)) return {};
  const std::string name = evalMissionName(p.missions[mission]);
  Plot pos, yaw;
  pos.title = name + ", tracking: position error over " + std::to_string(p.runs) + " runs (mean, 10-90 % band)";
  pos.x_label = "distance travelled [m]";
  pos.y_label = "position error [m]";
  yaw.title = name + ", tracking: yaw error (estimate - truth)";
  yaw.x_label = "distance travelled [m]";
  yaw.y_label = "yaw error [rad]";
  for (Plot* q : {&pos, &yaw}) q->width_px = 1100, q->height_px = 430;
  double ymax = 0.1, yawmax = 0.01;
  size_t colour = 0;
  for (EvalMethod method : p.methods) {
    // Samples of every run at the same marks (the truth does not depend on the seed).
    std::vector<const RunScores*> runs;
    for (const RunOutcome& o : r.outcomes) {
      const EvalJob& j = p.jobs[o.job];
      if (j.mode == RunMode::kTracking && j.method == method && j.mission == mission && j.sweep_parameter < 0)
        runs.push_back(&o.scores);
    }
    if (runs.empty()) continue;
    size_t n = runs.front()->distance_m.size();
    for (const RunScores* s : runs) n = std::min(n, s->distance_m.size());
    LineSeries lp, ly;
    lp.label = ly.label = std::string(evalMethodName(method)) + " mean (band: 10-90 %)";
    static const int kColours[] = {5, 2, 1, 3};
    lp.color = ly.color = paletteColor(kColours[colour % 4]);
    lp.band_alpha = ly.band_alpha = 0.22;
    std::vector<double> v(runs.size());
    for (size_t i = 0; i < n; ++i) {
      const double x = runs.front()->distance_m[i];
      for (int panel = 0; panel < 2; ++panel) {
        double sum = 0.0;
        for (size_t k = 0; k < runs.size(); ++k) {
          v[k] = panel == 0 ? runs[k]->position_error_m[i] : runs[k]->yaw_error_rad[i];
          sum += v[k];
        }
        std::sort(v.begin(), v.end());
        LineSeries& l = panel == 0 ? lp : ly;
        l.x.push_back(x);
        l.y.push_back(sum / double(runs.size()));
        l.band_low.push_back(quantile(v, 0.1));
        l.band_high.push_back(quantile(v, 0.9));
        if (panel == 0)
          ymax = std::max(ymax, quantile(v, 0.9));
        else
          yawmax = std::max({yawmax, std::abs(quantile(v, 0.1)), std::abs(quantile(v, 0.9))});
      }
    }
    pos.lines.push_back(std::move(lp));
    yaw.lines.push_back(std::move(ly));
    ++colour;
  }
  if (pos.lines.empty()) return {};
  const double xmax = std::max(1.0, p.mission_distance_m[mission]);
  pos.x_range = yaw.x_range = std::make_pair(0.0, xmax);
  pos.y_range = std::make_pair(0.0, ymax * 1.1);
  yaw.y_range = std::make_pair(-yawmax * 1.15, yawmax * 1.15);
  // The success bound, when it is in view.
  if (p.definitions.success_error_m < ymax * 1.1) {
    LineSeries b;
    b.label = "success bound " + fmt("%g m", p.definitions.success_error_m);
    b.x = {0.0, xmax};
    b.y = {p.definitions.success_error_m, p.definitions.success_error_m};
    b.color = Rgb{120, 120, 120};
    b.dashed = true;
    b.width_px = 1.0;
    pos.lines.push_back(b);
  }
  cv::Mat out;
  cv::vconcat(renderPlot(pos), renderPlot(yaw), out);
  return out;
}

cv::Mat sweepImage(const EvalResults& r) {
  const EvalPlan& p = r.plan;
  if (!p.sweep.enabled) return {};
  std::vector<cv::Mat> panels;
  for (int k = 0; k < kNumSweepParameters; ++k) {
    const SweepParameter sp = SweepParameter(k);
    const std::vector<double>& values = p.sweep.values(sp);
    std::vector<size_t> order(values.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return values[a] < values[b]; });
    Plot q;
    q.title = std::string("success rate vs ") + sweepParameterName(sp) + " (" + runModeName(p.sweep.mode) + ", " +
              std::to_string(p.sweep.runs) + " runs per point)";
    q.x_label = sweepParameterLabel(sp);
    q.y_label = "success rate [%]";
    q.width_px = 820;
    q.height_px = 520;
    q.y_range = std::make_pair(-3.0, 103.0);
    const double lo = values[order.front()], hi = values[order.back()];
    const double pad = hi > lo ? 0.04 * (hi - lo) : 0.5;
    q.x_range = std::make_pair(lo - pad, hi + pad);
    q.legend = LegendPosition::kBest;
    for (size_t mi = 0; mi < p.sweep.methods.size(); ++mi)
      for (size_t m = 0; m < p.missions.size(); ++m) {
        LineSeries l;
        l.label = std::string(evalMethodName(p.sweep.methods[mi])) + ", " + evalMissionName(p.missions[m]);
        l.color = paletteColor(m);
        l.dashed = methodObservations(p.sweep.methods[mi]) == ObservationSet::kSad;
        ScatterSeries dots;
        dots.color = l.color;
        dots.size_px = 4.0;
        for (size_t i : order) {
          const double rate = 100.0 * summarizeCell(r, p.sweep.mode, p.sweep.methods[mi], m, k, i)->success_rate;
          // Offset the lines by a hair so equal rates of different lines stay visible.
          const double y = rate + (double(mi * p.missions.size() + m) - 2.5) * 0.6;
          l.x.push_back(values[i]);
          l.y.push_back(y);
          dots.x.push_back(values[i]);
          dots.y.push_back(y);
        }
        q.lines.push_back(std::move(l));
        q.scatters.push_back(std::move(dots));
      }
    panels.push_back(renderPlot(q));
  }
  cv::Mat top, bottom, out;
  cv::hconcat(panels[0], panels[1], top);
  cv::hconcat(panels[2], panels[3], bottom);
  cv::vconcat(top, bottom, out);
  return out;
}

std::string reportMarkdown(const EvalResults& r) {
  const EvalPlan& p = r.plan;
  const EvalDefinitions& d = p.definitions;
  std::string s = "# flsim eval: the paper's localization and tracking experiments\n\n";
  s += "Protocol of Sec. IV run on flsim's simulated plant: " + std::to_string(p.runs) + " runs per cell, seed " +
       std::to_string(p.seed) + ", missions";
  for (int m : p.missions) s += " " + std::to_string(m);
  s += "; localization: N = " + std::to_string(p.localization_particles) + " particles uniform in a " +
       fmt("%g", p.localization_radius_m) +
       " m disc around the start, yaw uniform; tracking: N = " + std::to_string(p.tracking_particles) + " in a " +
       fmt("%g", p.tracking_radius_m) + " m disc, yaw = truth + U(-pi/20, pi/20). Definitions at the end.\n\n";

  if (hasMode(p, RunMode::kLocalization)) {
    s += "## Localization (the paper's Table I)\n\n";
    const auto ci = wilsonInterval95(p.runs / 2, p.runs);
    s += "Success rate and accuracy (mean ± std of the position error after convergence, successful runs only) "
         "[m]; the paper's figures in brackets. With " +
         std::to_string(p.runs) +
         " runs per cell a rate is known "
         "to within about ±" +
         fmt("%.0f", 50 * (ci.second - ci.first)) +
         " % (95 % Wilson interval at 50 %; "
         "results.json has each cell's interval).\n\n";
    s += "| |";
    for (int m : p.missions) s += " " + evalMissionName(m) + " success | accuracy [m] |";
    s += "\n|---|";
    for (size_t m = 0; m < p.missions.size(); ++m) s += "---|---|";
    s += "\n";
    for (EvalMethod method : p.methods) {
      s += std::string("| ") + evalMethodName(method) + " |";
      for (size_t m = 0; m < p.missions.size(); ++m) {
        const CellSummary c = *summarizeCell(r, RunMode::kLocalization, method, m);
        const auto paper = paperTableI(method, p.missions[m]);
        s += " " + rateText(c) + (paper ? " [" + pct(paper->success_rate) + "]" : "") + " | " + accuracyText(c) +
             (paper ? " [" + fmt("%.2f", paper->accuracy_mean_m) + " ± " + fmt("%.3g", paper->accuracy_std_m) + "]"
                    : "") +
             " |";
      }
      s += "\n";
    }
    s += "\nConvergence distance (successful runs: median / max [m]) and how the failed runs ended (final pose, "
         "see Definitions):\n\n| | mission | converged after (median / max) | failed runs |\n|---|---|---|---|\n";
    for (EvalMethod method : p.methods)
      for (size_t m = 0; m < p.missions.size(); ++m) {
        const CellSummary c = *summarizeCell(r, RunMode::kLocalization, method, m);
        std::string conv = c.convergence_median_m
                               ? fmt("%.0f", *c.convergence_median_m) + " / " + fmt("%.0f", *c.convergence_max_m) + " m"
                               : "-";
        std::string fail;
        for (const auto& [k, n] : c.failures) fail += (fail.empty() ? "" : ", ") + std::to_string(n) + " " + k;
        s += std::string("| ") + evalMethodName(method) + " | " + evalMissionName(p.missions[m]) + " | " + conv +
             " | " + (fail.empty() ? "none" : fail) + " |\n";
      }
    const std::vector<std::string> findings = expectedScienceFindings(r);
    if (!findings.empty()) {
      s += "\n### Expected science (issue 5) against the outcome\n\n";
      s += "Expected: PF-SAD loses about half its runs on the symmetric mission 3, PF-SAD+PRec succeeds in all. "
           "Computed from the runs above:\n\n";
      for (const std::string& f : findings) s += "- " + f + "\n";
    }
    s += "\n";
    for (size_t m = 0; m < p.missions.size(); ++m)
      for (const ExampleFigure& e : r.examples)
        if (e.mission == m)
          s += "![" + evalMissionName(p.missions[m]) + (e.failed ? " failed run" : " localization example") + "](" +
               exampleFigureName(p, m, e.failed) + ")\n";
    s += "\n";
  }

  if (hasMode(p, RunMode::kTracking)) {
    s += "## Tracking\n\n";
    s += "Position and yaw error over every 1 m sample of every run (the paper, all missions: position "
         "[0.18, 2.87] m, yaw [-0.041, 0.034] rad).\n\n";
    s += "| | mission | success | position error min / mean / max [m] | yaw error min / mean / max [rad] |\n"
         "|---|---|---|---|---|\n";
    for (EvalMethod method : p.methods)
      for (size_t m = 0; m < p.missions.size(); ++m) {
        const CellSummary c = *summarizeCell(r, RunMode::kTracking, method, m);
        s += std::string("| ") + evalMethodName(method) + " | " + evalMissionName(p.missions[m]) + " | " + rateText(c) +
             " | " + fmt("%.2f", c.position_error_min_m) + " / " + fmt("%.2f", c.position_error_mean_m) + " / " +
             fmt("%.2f", c.position_error_max_m) + " | " + fmt("%.3f", c.yaw_error_min_rad) + " / " +
             fmt("%.3f", c.yaw_error_mean_rad) + " / " + fmt("%.3f", c.yaw_error_max_rad) + " |\n";
      }
    s += "\n";
    for (size_t m = 0; m < p.missions.size(); ++m)
      s += "![" + evalMissionName(p.missions[m]) + " tracking](" + trackingFigureName(p, m) + ")\n";
    s += "\n";
  }

  if (p.sweep.enabled) {
    s += "## Sweep: where the method breaks\n\n";
    const auto ci = wilsonInterval95(p.sweep.runs / 2, p.sweep.runs);
    s += std::string("Success rate (") + runModeName(p.sweep.mode) + ", " + std::to_string(p.sweep.runs) +
         " runs per point, method and mission) as one parameter at a time moves away from the base options; the "
         "same seeds at every point of a parameter. One run is " +
         fmt("%.0f", 100.0 / double(p.sweep.runs)) + " % of a point and a rate near 50 % is known to within about ±" +
         fmt("%.0f", 50 * (ci.second - ci.first)) +
         " %, so read trends, not single steps. In the plot, lines are offset by up to ±1.5 % so that equal "
         "rates stay visible.\n\n";
    for (int k = 0; k < kNumSweepParameters; ++k) {
      const SweepParameter sp = SweepParameter(k);
      const std::vector<double>& values = p.sweep.values(sp);
      s += std::string("### ") + sweepParameterLabel(sp) + "\n\n| | mission |";
      for (double v : values) s += " " + sweepValueText(sp, v) + " |";
      s += "\n|---|---|";
      for (size_t i = 0; i < values.size(); ++i) s += "---|";
      s += "\n";
      for (EvalMethod method : p.sweep.methods)
        for (size_t m = 0; m < p.missions.size(); ++m) {
          s += std::string("| ") + evalMethodName(method) + " | " + evalMissionName(p.missions[m]) + " |";
          for (size_t v = 0; v < values.size(); ++v)
            s += " " + pct(summarizeCell(r, p.sweep.mode, method, m, k, v)->success_rate) + " |";
          s += "\n";
        }
      s += "\n";
      for (EvalMethod method : p.sweep.methods) s += "- " + breakSentence(r, method, sp) + "\n";
      s += "\n";
    }
    s += "![sweep](sweep.png)\n\n";
  }

  s += "## Definitions\n\n";
  s += "- **Samples**: the errors are taken every time the vehicle has travelled " + fmt("%g", d.sample_spacing_m) +
       " m (the paper: \"evaluated each time the vehicle navigates 1 meter\"), at the first sonar frame whose "
       "ground-truth path length reaches k x " +
       fmt("%g", d.sample_spacing_m) + " m, k = 1, 2, ...; the start (k = 0) is not a sample.\n";
  s += "- **Success**: from some sample to the end of the mission the position error stays below " +
       fmt("%g", d.success_error_m) + " m and |yaw error| below " + fmt("%g", d.success_yaw_rad) +
       " rad. A localizer is only useful if, once it has found the vehicle, it keeps it; a run that is right at "
       "the end by chance after a wrong lock, or that loses the vehicle again, is not a success. 1 m is the "
       "paper's own scale (its PF-SAD+PRec accuracies are 0.2-0.3 m, its tracking errors reach 2.9 m) and a "
       "seventh of the 7 m inspection standoff; 0.1 rad (5.7 deg) is 2.5 times the paper's worst tracking yaw "
       "error (0.041 rad).\n";
  s += "- **Convergence distance**: the distance travelled at the first sample of that good tail.\n";
  s += "- **Accuracy**: mean ± standard deviation of the position error over the samples from convergence to the "
       "end, pooled over the successful runs of the cell only (a failed run has no converged part). The paper does "
       "not say which samples it averages; its PF-SAD figures (4.95 ± 4.84 m on mission 3) suggest wrong locks "
       "are included, so this definition is stricter than the paper's for PF-SAD.\n";
  s += "- **Tracking summaries**: minimum, mean and maximum of the position and (signed) yaw error over every "
       "sample of every run of the cell.\n";
  s += "- **Failure classes** (from the last sample and the final pose of a failed run, first match): *yaw only* "
       "(the last sample is within the position bound), *near miss* (final position error below twice the bound: "
       "the vehicle was found but an excursion, typically dead reckoning on the return leg, broke the bound late), "
       "*mirrored twin* (the final estimate is the true pose rotated by about pi, within 20 deg, about an asset: "
       "same distance from it within 2 m, heading error equal to the rotation within 0.5 rad; SAD sees a box, "
       "which is symmetric under a half turn), *rotated about* an asset (the same rigid rotation by another "
       "angle), *lost* (anything else).\n";
  s += "- **Seeds**: run k of (mode, method, mission) uses a hash of (seed, mode, method, mission, k); sweep runs "
       "use another tag and the same seeds at every point of a parameter.\n\n";
  s += "## Configuration\n\n```json\n" + planJson(p).dump(2) + "\n```\n";
  return s;
}

std::vector<std::string> evalOutputNames(const EvalPlan& plan) {
  std::vector<std::string> names{"results.json", "runs.csv", "samples.csv", "report.md", "timing.json"};
  for (size_t m = 0; m < plan.missions.size(); ++m) {
    if (hasMode(plan, RunMode::kTracking)) names.push_back(trackingFigureName(plan, m));
    if (hasMode(plan, RunMode::kLocalization))
      for (const bool failed : {false, true}) names.push_back(exampleFigureName(plan, m, failed));
  }
  if (plan.sweep.enabled) names.push_back("sweep.png");
  return names;
}

void writeEvalOutputs(const EvalResults& r, StagedOutput& out, const json& extra_timing) {
  writeFileAtomic(out.path("results.json"), resultsJson(r).dump(2) + "\n");
  writeFileAtomic(out.path("runs.csv"), runsCsv(r));
  writeFileAtomic(out.path("samples.csv"), samplesCsv(r));
  writeFileAtomic(out.path("report.md"), reportMarkdown(r));
  for (size_t m = 0; m < r.plan.missions.size(); ++m) {
    const cv::Mat t = trackingErrorImage(r, m);
    if (!t.empty()) writeFileAtomic(out.path(trackingFigureName(r.plan, m)), encodePng(t));
  }
  for (const ExampleFigure& e : r.examples)
    writeFileAtomic(out.path(exampleFigureName(r.plan, e.mission, e.failed)), e.png);
  const cv::Mat sweep = sweepImage(r);
  if (!sweep.empty()) writeFileAtomic(out.path("sweep.png"), encodePng(sweep));
  json timing = {{"shards", r.shards}, {"runs", r.outcomes.size()}, {"runs_time_s", r.runs_time_s}};
  double run_sum = 0.0;
  for (const RunOutcome& o : r.outcomes) run_sum += o.wall_time_s;
  timing["sum_of_run_wall_times_s"] = run_sum;
  for (size_t m = 0; m < r.plan.missions.size(); ++m)
    timing["render_time_s"][evalMissionName(r.plan.missions[m])] = r.render_time_s[m];
  for (const auto& [k, v] : extra_timing.items()) timing[k] = v;
  writeFileAtomic(out.path("timing.json"), timing.dump(2) + "\n");
}

}  // namespace flsim
