// Progress of a long run: simulated time, steps/s and ETA, as a one-line bar on a terminal or plain lines.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace sheetflow {

class Progress {
 public:
  // total_s: simulated time to reach; quiet: print nothing.
  Progress(std::string label, double total_s, bool quiet);
  // Prints at most every 0.5 s (terminal) or 10 s (log).
  void update(double simulated_s, std::uint64_t steps);
  void finish(double simulated_s, std::uint64_t steps);

 private:
  void print(double simulated_s, std::uint64_t steps, bool final);

  std::string label_;
  double total_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
  std::uint64_t start_steps_ = 0;
  double start_t_ = 0.0;  // simulated time at the first update, s
  bool started_ = false;
};

std::string format_duration(double seconds);

}  // namespace sheetflow
