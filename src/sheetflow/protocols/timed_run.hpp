// The plain protocol: advance a Simulation for a duration, calling observers at a fixed interval.
#pragma once

#include <vector>

#include "sheetflow/engine/observer.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/progress.hpp"

namespace sheetflow {

struct TimedRunResult {
  std::uint64_t steps = 0;
  double wall_seconds = 0.0;
};

// Observes at the start, every output interval (rounded to whole steps) and at the end. Stops with
// std::runtime_error (after calling the observers' finish) if the state turns non-finite.
TimedRunResult run_for_duration(Simulation& sim, double duration_s, double output_interval_s,
                                const std::vector<Observer*>& observers, Progress* progress);

}  // namespace sheetflow
