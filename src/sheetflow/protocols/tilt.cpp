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

double hold_and_measure(Simulation& sim, double hold_s, double check_s) {
  const double dt = sim.options().dt;
  const auto total = static_cast<std::uint64_t>(std::llround(hold_s / dt));
  const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(check_s / dt)));
  const Bodies& b = sim.world().bodies;
  std::vector<double> last_x(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) last_x[i] = b.position[i].x;
  const double lx = sim.world().box.length_x();
  double sum = 0.0;
  std::size_t mobile = 0;
  for (std::size_t i = 0; i < b.size(); ++i) mobile += !b.frozen(i);
  for (std::uint64_t done = 0; done < total;) {
    const std::uint64_t n = std::min(every, total - done);
    sim.run_steps(n);
    done += n;
    if (const auto bad = find_non_finite_state(sim.world())) throw std::runtime_error(*bad);
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (b.frozen(i)) continue;
      double dx = b.position[i].x - last_x[i];
      dx -= lx * std::nearbyint(dx / lx);
      sum += dx;
      last_x[i] = b.position[i].x;
    }
  }
  return mobile ? sum / static_cast<double>(mobile) : 0.0;
}

bool TiltProtocol::hold_at(Simulation& sim, double angle, HoldRecord::Phase phase, TiltResult& r,
                           const HoldCallback& on_hold) const {
  set_tilt(sim.world(), g_, angle);
  sim.refresh_forces();
  HoldRecord h;
  h.phase = phase;
  h.angle_deg = angle;
  h.mean_displacement_m = hold_and_measure(sim, s_.hold_s, s_.check_interval_s);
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
