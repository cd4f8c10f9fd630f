// Critical-angle experiment driver: job list, per-job case, settle then tilt.
#include "sheetflow/protocols/critical_angle.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "sheetflow/io/binary_stream.hpp"
#include "sheetflow/io/checkpoint.hpp"

#include "sheetflow/protocols/timed_run.hpp"
#include "sheetflow/scene/scene_builder.hpp"

namespace sheetflow {

std::string CriticalAngleJob::name() const {
  char buf[96];
  std::snprintf(buf, sizeof buf, "ratio%.4g_gamma%.4gpi_seed%llu", r2_over_r1, gamma2_rad / std::numbers::pi,
                static_cast<unsigned long long>(seed));
  return buf;
}

std::vector<CriticalAngleJob> critical_angle_jobs(const CaseSpec& spec) {
  if (!spec.critical_angle) throw std::invalid_argument("the case has no [critical_angle] table");
  const auto& a = *spec.critical_angle;
  std::vector<CriticalAngleJob> jobs;
  std::size_t shape = 0;
  for (const double ratio : a.r2_over_r1) {
    for (const double g2 : a.gamma2_rad) {
      // A sphere does not depend on the ratio: list it once.
      if (g2 == 0.0 && ratio != a.r2_over_r1.front()) continue;
      for (std::size_t k = 0; k < a.repeats; ++k) jobs.push_back({shape, ratio, g2, spec.seed + k, k});
      ++shape;
    }
  }
  return jobs;
}

CaseSpec case_for_job(const CaseSpec& spec, const CriticalAngleJob& job) {
  CaseSpec c = spec;
  GrainGroupSpec& g = c.grains.at(0);
  g.shape = job.gamma2_rad == 0.0 ? ShapeKind::sphere : ShapeKind::composite;
  g.r2_over_r1 = job.r2_over_r1;
  g.gamma2_rad = job.gamma2_rad;
  c.seed = job.seed;
  return c;
}

TiltSettings tilt_settings(const CriticalAngleSpec& a, double d_n) {
  TiltSettings s;
  s.step_deg = a.step_deg;
  s.hold_s = a.hold_s;
  s.coarse_step_deg = a.coarse_step_deg;
  s.start_deg = a.start_deg;
  s.max_deg = a.max_deg;
  s.failure_displacement_m = a.failure_displacement * d_n;
  s.repose_step_deg = a.repose_step_deg;
  // The bed has stopped when it moves no more than the stricter criterion allows (the failure criterion when
  // the two are equal, as by default).
  if (a.plain_protocol()) s.repose_displacement_m = a.slip_displacement * d_n;
  s.rest_speed_m_per_s = a.rest_speed * d_n;
  s.end_hold_at_rest = a.end_hold_at_rest;
  s.min_hold_s = a.min_hold_s;
  return s;
}

namespace {

// The protocol part of a job's checkpoint.
struct JobState {
  std::uint8_t tilting = 0;       // 0: settling
  std::uint64_t settle_steps = 0; // done (settling)
  std::string tilt, stable;       // TiltProgress; the stable state's checkpoint bytes (bracketing only)
  std::string encode() const {
    BinaryOut o;
    o.put(tilting), o.put(settle_steps), o.put(tilt), o.put(stable);
    return o.bytes();
  }
  static JobState decode(const std::string& bytes) {
    BinaryIn in(bytes, "critical-angle job state in the checkpoint");
    JobState j;
    in.get(j.tilting), in.get(j.settle_steps), in.get(j.tilt), in.get(j.stable);
    if (!in.at_end()) throw std::runtime_error("critical-angle job state: trailing bytes (corrupt?)");
    return j;
  }
};

}  // namespace

CriticalAngleOutcome run_critical_angle_job(const CaseSpec& spec, const CriticalAngleJob& job,
                                            const HoldCallback& on_hold, const CriticalAngleControl& control) {
  const auto start = std::chrono::steady_clock::now();
  const CaseSpec c = case_for_job(spec, job);
  World world = build_world(c);
  // All mobile bodies are identical: take the first one's shape for d_n and the shape factors.
  std::size_t first = 0;
  while (first < world.bodies.size() && world.bodies.frozen(first)) ++first;
  if (first == world.bodies.size()) throw std::invalid_argument("the critical-angle case has no mobile body");
  const ShapeRecord& rec = world.shapes[world.bodies.shape[first]];
  const CompositeShape shape = rec.gamma2 == 0.0 ? CompositeShape::sphere(rec.r1) : CompositeShape(rec.r1, rec.r2, rec.gamma2);
  auto sim = make_simulation(c, world);
  const double g = norm(c.domain.gravity_m_per_s2);
  set_tilt(sim->world(), g, 0.0);
  sim->refresh_forces();
  const auto& a = *c.critical_angle;

  CriticalAngleOutcome out;
  out.job = job;
  out.d_n_m = shape.equivalent_diameter();
  out.factors = shape.shape_factors();
  const auto done = [&](bool finished) {
    out.finished = finished;
    out.steps = sim->world().step;
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  };
  JobState state;
  std::optional<TiltProgress> progress;
  std::unique_ptr<Simulation> stable;
  if (control.resume) {
    state = JobState::decode(restore_checkpoint_bytes(*control.resume, job.name() + " checkpoint", *sim));
    if (state.tilting) {
      progress = TiltProgress::decode(state.tilt);
      if (!state.stable.empty()) {
        stable = make_simulation(c, world);
        restore_checkpoint_bytes(state.stable, job.name() + " checkpoint (stable state)", *stable);
      }
    }
  }
  CheckpointSchedule schedule(control.every, sim->world().step);
  if (!state.tilting) {
    TimedRunControl settle;
    settle.resume = control.resume != nullptr;
    settle.resume_steps = state.settle_steps;
    settle.checkpoint_every = control.every;
    settle.stop_requested = control.stop_requested;
    if (control.save) {
      settle.encode_checkpoint = [&](std::uint64_t steps) {
        JobState j;
        j.settle_steps = steps;
        return checkpoint_bytes(*sim, j.encode());
      };
      settle.save_checkpoint = control.save;
    }
    // Polled a hundred times in the settling; the trajectory does not depend on how the steps are grouped.
    if (!run_for_duration(*sim, a.settle_s, a.settle_s / 100.0, {}, nullptr, settle).finished) return done(false);
  }
  TiltControl tilt;
  tilt.resume = progress ? &*progress : nullptr;
  tilt.resume_stable = stable.get();
  tilt.stop_requested = control.stop_requested;
  tilt.save_due = [&]() { return schedule.due(sim->world().step); };
  if (control.save) {
    tilt.encode = [&](const TiltProgress& p, const Simulation* st) {
      JobState j;
      j.tilting = 1;
      j.tilt = p.encode();
      if (st) j.stable = checkpoint_bytes(*st, "");
      return checkpoint_bytes(*sim, j.encode());
    };
    tilt.save = control.save;
  }
  const TiltSettings settings = tilt_settings(a, out.d_n_m);
  const bool finished = TiltProtocol(settings, g).run(*sim, out.tilt, on_hold, tilt);
  if (a.plain_protocol())
    out.slip_deg = critical_deg_at_threshold(out.tilt, settings, a.slip_displacement * out.d_n_m);
  return done(finished);
}

}  // namespace sheetflow
