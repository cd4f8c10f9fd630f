// When a long run writes its next checkpoint: every so many steps, every so many wall-clock seconds, or both
// (whichever comes first); protocols ask at their output times only, where every output file is whole.
#pragma once

#include <chrono>
#include <cstdint>

namespace sheetflow {

struct CheckpointEvery {
  std::uint64_t steps = 0;  // 0: not by steps
  double wall_s = 0.0;      // 0: not by wall-clock time
};

class CheckpointSchedule {
 public:
  CheckpointSchedule(const CheckpointEvery& every, std::uint64_t step_now)
      : every_(every), last_step_(step_now), last_wall_(std::chrono::steady_clock::now()) {}
  // Whether a checkpoint is due at `step`; if so, the schedule restarts from here.
  bool due(std::uint64_t step) {
    const auto now = std::chrono::steady_clock::now();
    const bool by_steps = every_.steps > 0 && step - last_step_ >= every_.steps;
    const bool by_time = every_.wall_s > 0.0 && std::chrono::duration<double>(now - last_wall_).count() >= every_.wall_s;
    if (!by_steps && !by_time) return false;
    restart(step);
    return true;
  }
  void restart(std::uint64_t step) {
    last_step_ = step;
    last_wall_ = std::chrono::steady_clock::now();
  }

 private:
  CheckpointEvery every_;
  std::uint64_t last_step_;
  std::chrono::steady_clock::time_point last_wall_;
};

}  // namespace sheetflow
