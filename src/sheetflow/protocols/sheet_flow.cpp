// Sheet-flow protocol: still-water settling, wave periods, per-step transport integration.
#include "sheetflow/protocols/sheet_flow.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sheetflow/engine/state_check.hpp"

namespace sheetflow {

namespace {

void check_state(const Simulation& sim) {
  if (const auto bad = find_non_finite_state(sim.world())) throw std::runtime_error(*bad);
  const Bodies& b = sim.world().bodies;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!b.frozen(i) && b.position[i].z < 0.0) {
      std::ostringstream m;
      m << "body " << i << " went through the base (z = " << b.position[i].z
        << " m): the contacts are too soft for the flow; raise material.normal_stiffness_N_per_m or lower the time step";
      throw std::runtime_error(m.str());
    }
  }
}

}  // namespace

SheetFlowResult run_sheet_flow(Simulation& sim, const SheetFlowSettings& s, SheetFlowSink& sink, Progress* progress) {
  FluidCoupling* fluid = sim.fluid();
  if (!fluid) throw std::invalid_argument("the sheet-flow experiment needs a [fluid]");
  const auto start_wall = std::chrono::steady_clock::now();
  const double dt = sim.options().dt;
  const double t0 = sim.world().time;
  const double forcing_start = t0 + s.settle_s;
  fluid->start_forcing_at(forcing_start);
  sim.refresh_forces();

  const double T = s.period_s;
  const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(s.output_interval_s / dt)));
  const auto settle_steps = static_cast<std::uint64_t>(std::llround(s.settle_s / dt));
  const auto forcing_steps = static_cast<std::uint64_t>(std::llround(static_cast<double>(s.periods) * T / dt));
  const auto sample = [&]() {
    FluxSample f;
    f.time_s = sim.world().time;
    f.phase = (f.time_s - forcing_start) / T;
    f.free_stream_m_per_s = fluid->free_stream().velocity_m_per_s(f.time_s);
    f.transport_rate_m2_per_s = transport_rate_m2_per_s(sim.world());
    f.levels = bed_levels(sim.world(), s.levels, f.free_stream_m_per_s, s.velocity_scale_m_per_s);
    sink.flux(sim, f);
  };

  SheetFlowResult r;
  r.forcing_start_s = forcing_start;
  std::uint64_t step = 0;
  sample();
  for (; step < settle_steps; ++step) {
    sim.step();
    if ((step + 1) % every == 0) {
      check_state(sim);
      sample();
      if (progress) progress->update(sim.world().time - t0, step + 1);
    }
  }

  // Half cycle h = 0, 1, 2, ... spans [h T/2, (h + 1) T/2) after the forcing start.
  CycleRecord half, period;
  const auto open = [&](CycleRecord& c, std::size_t p, const char* part, double start) {
    c = CycleRecord{};
    c.period = p;
    c.part = part;
    c.start_s = start;
    c.scored = p >= s.discarded_periods;
  };
  open(half, 0, "first_half", forcing_start);
  open(period, 0, "period", forcing_start);
  std::size_t half_index = 0, next_profile = 0;
  const std::size_t phases = s.profile_phases;
  double q_prev = transport_rate_m2_per_s(sim.world());
  for (std::uint64_t k = 0; k < forcing_steps; ++k, ++step) {
    sim.step();
    const double q = transport_rate_m2_per_s(sim.world());
    const double dq = 0.5 * (q + q_prev) * dt;
    q_prev = q;
    half.transport_m2 += dq;
    period.transport_m2 += dq;
    for (CycleRecord* c : {&half, &period})
      if (std::abs(q) > std::abs(c->peak_rate_m2_per_s)) c->peak_rate_m2_per_s = q;
    const double t_rel = static_cast<double>(k + 1) * dt;  // exact multiples of dt, not accumulated time
    // Profiles at phases j / phases of every scored period.
    while (phases > 0) {
      const std::size_t p = next_profile / phases, j = next_profile % phases;
      const double at = (static_cast<double>(p) + static_cast<double>(j) / static_cast<double>(phases)) * T;
      if (p >= s.periods || t_rel + 0.5 * dt < at) break;
      if (p >= s.discarded_periods) sink.profile(sim, p, static_cast<double>(j) / static_cast<double>(phases));
      ++next_profile;
    }
    const bool last = k + 1 == forcing_steps;
    const auto h = static_cast<std::size_t>(std::floor((t_rel + 0.5 * dt) / (0.5 * T)));
    if (h > half_index || last) {
      half.end_s = sim.world().time;
      r.cycles.push_back(half);
      sink.cycle(half);
      if (half_index % 2 == 1 || last) {
        period.end_s = sim.world().time;
        r.cycles.push_back(period);
        sink.cycle(period);
        open(period, (half_index + 1) / 2, "period", sim.world().time);
      }
      half_index = h;
      open(half, h / 2, h % 2 == 0 ? "first_half" : "second_half", sim.world().time);
    }
    if ((step + 1) % every == 0 || last) {
      check_state(sim);
      sample();
      if (progress) progress->update(sim.world().time - t0, step + 1);
    }
  }
  if (progress) progress->finish(sim.world().time - t0, step);
  r.steps = step;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_wall).count();
  return r;
}

}  // namespace sheetflow
