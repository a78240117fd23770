#pragma once
// Progress of a long run: a bar with rate and ETA redrawn in place on a terminal, plain lines at
// a fixed interval otherwise (logs of cluster jobs stay readable).
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace flsim {

class ProgressReporter {
 public:
  /// Reports on `stream`. `tty` < 0 asks isatty(fileno(stream)); 0 / 1 force plain lines / bar.
  /// `total` is the number of work items of this run (> 0 to report anything).
  ProgressReporter(std::FILE* stream, std::string label, long total, int tty = -1, double line_interval_s = 10.0);

  /// Thread-safe; cheap when it decides not to print (at most ~10 redraws per second).
  void update(long done);
  /// Prints the final state (and ends the bar's line).
  void finish(long done);

  /// The text of one report (no newline): "label: 120/400 (30.0%) 95.1 img/s ETA 0:03", with a
  /// bar in front when `bar` is set. Exposed for tests.
  static std::string format(const std::string& label, long done, long total, double elapsed_s, bool bar);

 private:
  void print(long done, bool final);

  std::FILE* stream_;
  std::string label_;
  long total_;
  bool tty_;
  double interval_s_;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
  bool printed_{false};
};

}  // namespace flsim
