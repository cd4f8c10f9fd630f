// The plain protocol: advance a Simulation for a duration, calling observers at a fixed interval.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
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
  // Checkpoints: `encode_checkpoint` gives the checkpoint of the current state (called at the start and at
  // every output time that passed the run-time guards, after the observers); `save_checkpoint` writes one.
  // A guard stop saves the last sound state's checkpoint: the final checkpoint is one output interval old.
  std::function<std::string(std::uint64_t steps_done)> encode_checkpoint;
  std::function<void(const std::string& checkpoint)> save_checkpoint;
  std::function<bool()> stop_requested;                      // polled at output times (SIGINT, SIGTERM)
  double stop_at_s = 0.0;  // stop at the first output time this long after the run's start (0: never)
};

// Observes at the start (not when resuming: that output was written before the checkpoint), every output
// interval (rounded to whole steps) and at the end. Stops with std::runtime_error if the state turns
// unsound (engine/state_check.hpp), after saving the last sound checkpoint; the observers' files are then
// left unfinished (`.partial`, flushed when they are destroyed), consistent with that checkpoint.
TimedRunResult run_for_duration(Simulation& sim, double duration_s, double output_interval_s,
                                const std::vector<Observer*>& observers, Progress* progress,
                                const TimedRunControl& control = {});

}  // namespace sheetflow
