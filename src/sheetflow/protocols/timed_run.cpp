// Timed run with periodic observation and a finite-state guard.
#include "sheetflow/protocols/timed_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "sheetflow/engine/state_check.hpp"

namespace sheetflow {

TimedRunResult run_for_duration(Simulation& sim, double duration_s, double interval_s,
                                const std::vector<Observer*>& observers, Progress* progress,
                                const TimedRunControl& control) {
  const double dt = sim.options().dt;
  const auto total = static_cast<std::uint64_t>(std::llround(duration_s / dt));
  const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval_s / dt)));
  std::uint64_t done = control.resume ? control.resume_steps : 0;
  const std::uint64_t first = done;
  const double t0 = sim.world().time - static_cast<double>(done) * dt;  // the run's start
  const auto start = std::chrono::steady_clock::now();
  if (!control.resume)
    for (Observer* o : observers) o->observe(sim);
  CheckpointSchedule schedule(control.checkpoint_every, done);
  const bool checkpointing = control.encode_checkpoint && control.save_checkpoint;
  std::string sound;  // the checkpoint of the latest state that passed the guards
  if (checkpointing) sound = control.encode_checkpoint(done);
  TimedRunResult r;
  while (done < total) {
    // Outputs stay on the multiples of `every` since the run's start, whatever the resumes.
    const std::uint64_t n = std::min(every - done % every, total - done);
    sim.run_steps(n);
    done += n;
    if (const auto bad = find_unsound_state(sim)) {
      if (checkpointing) control.save_checkpoint(sound);
      throw std::runtime_error(*bad);
    }
    if (progress) progress->update(sim.world().time - t0, done);
    if (done == total) break;
    for (Observer* o : observers) o->observe(sim);
    const bool stopping = (control.stop_at_s > 0.0 && static_cast<double>(done) * dt >= control.stop_at_s - 0.5 * dt) ||
                          (control.stop_requested && control.stop_requested());
    if (checkpointing) {
      sound = control.encode_checkpoint(done);
      if (schedule.due(done) || stopping) control.save_checkpoint(sound);
    }
    if (stopping) {
      r.finished = false;
      break;
    }
  }
  if (r.finished) {
    for (Observer* o : observers) o->finish(sim);
    if (progress) progress->finish(sim.world().time - t0, done);
  }
  r.steps = done - first;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace sheetflow
