// Terminal progress bar and log-friendly progress lines.
#include "sheetflow/io/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace sheetflow {

std::string format_duration(double s) {
  char buf[32];
  if (!std::isfinite(s)) return "?";
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), (static_cast<int>(s) % 3600) / 60);
  return buf;
}

Progress::Progress(std::string label, double total_s, bool quiet)
    : label_(std::move(label)), total_(total_s), quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::update(double simulated_s, std::uint64_t steps) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!started_) {
    started_ = true;
    start_ = last_ = now;
    start_steps_ = steps;
    start_t_ = simulated_s;
    return;
  }
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.5 : 10.0)) return;
  last_ = now;
  print(simulated_s, steps, false);
}

void Progress::finish(double simulated_s, std::uint64_t steps) {
  if (quiet_) return;
  print(simulated_s, steps, true);
}

void Progress::print(double t, std::uint64_t steps, bool final) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = wall > 0 ? static_cast<double>(steps - start_steps_) / wall : 0.0;
  const double frac = total_ > 0 ? std::min(1.0, t / total_) : 1.0;
  // From this invocation's own pace: a run continued from a checkpoint starts part-way.
  const double done_here = t - start_t_;
  const double eta = done_here > 0 ? wall * std::max(0.0, total_ - t) / done_here : NAN;
  char line[256];
  if (tty_) {
    const int width = 24, filled = static_cast<int>(frac * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::snprintf(line, sizeof line, "\r%s [%s] %5.1f%%  t = %.4g / %.4g s  %.3g steps/s  ETA %s   ", label_.c_str(),
                  bar.c_str(), 100 * frac, t, total_, rate, format_duration(eta).c_str());
    std::fputs(line, stderr);
    if (final) std::fputs("\n", stderr);
  } else {
    std::snprintf(line, sizeof line, "%s: %5.1f%%  t = %.4g / %.4g s  %.3g steps/s  elapsed %s  ETA %s\n",
                  label_.c_str(), 100 * frac, t, total_, rate, format_duration(wall).c_str(),
                  final ? "0s" : format_duration(eta).c_str());
    std::fputs(line, stderr);
  }
  std::fflush(stderr);
}

}  // namespace sheetflow
