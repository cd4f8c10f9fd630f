// The plain protocol: advance a Simulation for a duration, calling observers at a fixed interval.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "sheetflow/engine/observer.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/progress.hpp"
#include "sheetflow/protocols/checkpoint_schedule.hpp"

namespace sheetflow {

struct TimedRunResult {
  std::uint64_t steps = 0;  // done by this call
  double wall_seconds = 0.0;
  bool finished = true;     // false: stopped early (stop_requested) with a checkpoint
};

// Checkpoints and stopping. The protocol's whole state is the number of steps done since the run began.
struct TimedRunControl {
  bool resume = false;              // the Simulation was restored from a checkpoint taken after resume_steps
  std::uint64_t resume_steps = 0;
  CheckpointEvery checkpoint_every;
  std::function<void(std::uint64_t steps_done)> checkpoint;  // called at output times, after the observers
  std::function<bool()> stop_requested;                      // polled at output times (SIGINT, SIGTERM)
  double stop_at_s = 0.0;  // stop at the first output time this long after the run's start (0: never)
};

// Observes at the start (not when resuming: that output was written before the checkpoint), every output
// interval (rounded to whole steps) and at the end. Stops with std::runtime_error (after calling the
// observers' finish) if the state turns non-finite.
TimedRunResult run_for_duration(Simulation& sim, double duration_s, double output_interval_s,
                                const std::vector<Observer*>& observers, Progress* progress,
                                const TimedRunControl& control = {});

}  // namespace sheetflow
