#include "flsim/dataset/progress.h"

#include <unistd.h>

#include <cmath>

namespace flsim {

ProgressReporter::ProgressReporter(std::FILE* stream, std::string label, long total, int tty, double line_interval_s)
    : stream_(stream),
      label_(std::move(label)),
      total_(total),
      tty_(tty < 0 ? (stream && ::isatty(::fileno(stream))) : tty > 0),
      interval_s_(tty_ ? 0.1 : line_interval_s),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

std::string ProgressReporter::format(const std::string& label, long done, long total, double elapsed_s, bool bar) {
  const double frac = total > 0 ? double(done) / double(total) : 1.0;
  const double rate = elapsed_s > 0.0 ? double(done) / elapsed_s : 0.0;
  char eta[32] = "--:--";
  if (rate > 0.0 && done < total) {
    const long s = long(std::ceil(double(total - done) / rate));
    std::snprintf(eta, sizeof eta, "%ld:%02ld", s / 60, s % 60);
  } else if (done >= total) {
    std::snprintf(eta, sizeof eta, "0:00");
  }
  char text[256];
  std::string prefix;
  if (bar) {
    constexpr int kWidth = 30;
    const int filled = int(std::lround(frac * kWidth));
    prefix = "[" + std::string(size_t(filled), '#') + std::string(size_t(kWidth - filled), '.') + "] ";
  }
  std::snprintf(text, sizeof text, "%s: %s%ld/%ld (%.1f%%) %.1f img/s ETA %s", label.c_str(), prefix.c_str(), done,
                total, 100.0 * frac, rate, eta);
  return text;
}

void ProgressReporter::print(long done, bool final) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const std::string text = format(label_, done, total_, elapsed, tty_);
  if (tty_)
    std::fprintf(stream_, "\r%s\033[K%s", text.c_str(), final ? "\n" : "");
  else
    std::fprintf(stream_, "%s\n", text.c_str());
  std::fflush(stream_);
  last_ = now;
  printed_ = true;
}

void ProgressReporter::update(long done) {
  if (!stream_ || total_ <= 0) return;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // another thread is reporting
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_s_) return;
  print(done, false);
}

void ProgressReporter::finish(long done) {
  if (!stream_ || total_ <= 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  print(done, true);
}

}  // namespace flsim
