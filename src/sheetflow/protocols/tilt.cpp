// Tilting-bed protocol: plain fine steps, or coarse bracketing then fine steps from the saved stable state.
#include "sheetflow/protocols/tilt.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sheetflow/engine/state_check.hpp"

namespace sheetflow {

void set_tilt(World& w, double g, double angle_deg) {
  const double a = angle_deg * std::numbers::pi / 180.0;
  w.gravity = {g * std::sin(a), 0.0, -g * std::cos(a)};
}

HoldMeasure hold_and_measure(Simulation& sim, const TiltSettings& s) {
  const double dt = sim.options().dt;
  const auto total = static_cast<std::uint64_t>(std::llround(s.hold_s / dt));
  const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(s.check_interval_s / dt)));
  const auto min_steps = static_cast<std::uint64_t>(std::llround(s.min_hold_s / dt));
  const Bodies& b = sim.world().bodies;
  std::vector<Vec3> last(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) last[i] = b.position[i];
  const Box& box = sim.world().box;
  double sum = 0.0;
  std::size_t mobile = 0;
  for (std::size_t i = 0; i < b.size(); ++i) mobile += !b.frozen(i);
  HoldMeasure m;
  int quiet_intervals = 0;
  std::uint64_t done = 0;
  while (done < total) {
    const std::uint64_t n = std::min(every, total - done);
    sim.run_steps(n);
    done += n;
    if (const auto bad = find_non_finite_state(sim.world())) throw std::runtime_error(*bad);
    double max_step2 = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (b.frozen(i)) continue;
      const Vec3 d = box.minimum_image(b.position[i] - last[i]);
      sum += d.x;
      max_step2 = std::max(max_step2, dot(d, d));
      last[i] = b.position[i];
    }
    if (s.rest_speed_m_per_s > 0.0) {
      const double limit = s.rest_speed_m_per_s * static_cast<double>(n) * dt;
      quiet_intervals = max_step2 < limit * limit ? quiet_intervals + 1 : 0;
      if (quiet_intervals >= 2 && std::isnan(m.rest_at_s)) m.rest_at_s = static_cast<double>(done) * dt;
      if (quiet_intervals >= 2 && s.end_hold_at_rest && done >= min_steps) break;
    }
  }
  m.held_s = static_cast<double>(done) * dt;
  m.mean_displacement_m = mobile ? sum / static_cast<double>(mobile) : 0.0;
  return m;
}

bool TiltProtocol::hold_at(Simulation& sim, double angle, HoldRecord::Phase phase, TiltResult& r,
                           const HoldCallback& on_hold) const {
  set_tilt(sim.world(), g_, angle);
  sim.refresh_forces();
  HoldRecord h;
  h.phase = phase;
  h.angle_deg = angle;
  const HoldMeasure m = hold_and_measure(sim, s_);
  h.mean_displacement_m = m.mean_displacement_m;
  h.held_s = m.held_s;
  h.rest_at_s = m.rest_at_s;
  h.moved = h.mean_displacement_m > s_.failure_displacement_m;
  r.holds.push_back(h);
  if (on_hold) on_hold(h);
  return h.moved;
}

double TiltProtocol::bracket(Simulation& sim, Simulation& stable, TiltResult& r, const HoldCallback& on_hold) const {
  double last_stable = s_.start_deg - s_.coarse_step_deg;
  stable = sim;
  for (int k = 0;; ++k) {
    const double angle = s_.start_deg + k * s_.coarse_step_deg;
    if (angle > s_.max_deg + 1e-9) break;
    if (hold_at(sim, angle, HoldRecord::Phase::bracket, r, on_hold)) break;
    last_stable = angle;
    stable = sim;
  }
  return last_stable;
}

void TiltProtocol::refine(Simulation& sim, double from_deg, TiltResult& r, const HoldCallback& on_hold) const {
  for (int k = 1;; ++k) {
    // Angles as start + k * step (not repeated additions), so they are exact multiples of the step.
    const double angle = from_deg + k * s_.step_deg;
    if (angle > s_.max_deg + 1e-9) return;
    if (hold_at(sim, angle, HoldRecord::Phase::refine, r, on_hold)) {
      r.failed = true;
      r.failure_deg = angle;
      // No critical angle when not even the first angle held (the bed was not stable when the tilt began).
      const double last = angle - s_.step_deg;
      r.critical_deg = last >= s_.start_deg - 1e-9 ? last : std::numeric_limits<double>::quiet_NaN();
      return;
    }
  }
}

void TiltProtocol::repose(Simulation& sim, TiltResult& r, const HoldCallback& on_hold) const {
  if (!r.failed || s_.repose_step_deg <= 0.0) return;
  for (int k = 1;; ++k) {
    const double angle = r.failure_deg - k * s_.repose_step_deg;
    if (angle < -1e-9) {
      r.repose_deg = 0.0;
      return;
    }
    if (!hold_at(sim, angle, HoldRecord::Phase::repose, r, on_hold)) {
      r.repose_deg = angle;
      return;
    }
  }
}

TiltResult TiltProtocol::run(Simulation& sim, const HoldCallback& on_hold) const {
  TiltResult r;
  if (s_.coarse_step_deg > 0.0) {
    Simulation stable = sim;
    // If the very first coarse hold fails, refine from the settled state upwards from start_deg.
    const double from = std::max(bracket(sim, stable, r, on_hold), s_.start_deg - s_.step_deg);
    sim = stable;
    refine(sim, from, r, on_hold);
  } else {
    refine(sim, s_.start_deg - s_.step_deg, r, on_hold);
  }
  repose(sim, r, on_hold);
  return r;
}

}  // namespace sheetflow
