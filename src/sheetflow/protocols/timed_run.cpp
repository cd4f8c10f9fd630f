// Timed run with periodic observation and a finite-state guard.
#include "sheetflow/protocols/timed_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "sheetflow/engine/state_check.hpp"

namespace sheetflow {

TimedRunResult run_for_duration(Simulation& sim, double duration_s, double interval_s,
                                const std::vector<Observer*>& observers, Progress* progress) {
  const double dt = sim.options().dt;
  const auto total = static_cast<std::uint64_t>(std::llround(duration_s / dt));
  const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval_s / dt)));
  const double t0 = sim.world().time;
  const auto start = std::chrono::steady_clock::now();
  for (Observer* o : observers) o->observe(sim);
  std::uint64_t done = 0;
  while (done < total) {
    const std::uint64_t n = std::min(every, total - done);
    sim.run_steps(n);
    done += n;
    if (const auto bad = find_non_finite_state(sim.world())) {
      for (Observer* o : observers) o->finish(sim);
      throw std::runtime_error(*bad);
    }
    if (done < total)
      for (Observer* o : observers) o->observe(sim);
    if (progress) progress->update(sim.world().time - t0, done);
  }
  for (Observer* o : observers) o->finish(sim);
  if (progress) progress->finish(sim.world().time - t0, done);
  return {done, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

}  // namespace sheetflow
