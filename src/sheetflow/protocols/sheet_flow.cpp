// Sheet-flow protocol: still-water settling, wave periods, per-step transport integration, checkpoints.
#include "sheetflow/protocols/sheet_flow.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sheetflow/engine/state_check.hpp"
#include "sheetflow/io/binary_stream.hpp"

namespace sheetflow {

namespace {

// The shared run-time guards (a grain through the base included: the box floor is the base plane). On a
// stop the last sound state's checkpoint is saved first.
void check_state(const Simulation& sim, const SheetFlowControl& control, const std::string& sound) {
  if (const auto bad = find_unsound_state(sim)) {
    if (control.save_checkpoint && !sound.empty()) control.save_checkpoint(sound);
    throw std::runtime_error(*bad);
  }
}

void put_cycle(BinaryOut& o, const CycleRecord& c) {
  o.put(static_cast<std::uint64_t>(c.period));
  o.put(c.part);
  o.put(c.start_s), o.put(c.end_s), o.put(c.transport_m2), o.put(c.peak_rate_m2_per_s);
  o.put(static_cast<std::uint8_t>(c.scored));
}

CycleRecord get_cycle(BinaryIn& in) {
  CycleRecord c;
  c.period = static_cast<std::size_t>(in.get<std::uint64_t>());
  in.get(c.part);
  in.get(c.start_s), in.get(c.end_s), in.get(c.transport_m2), in.get(c.peak_rate_m2_per_s);
  c.scored = in.get<std::uint8_t>() != 0;
  return c;
}

}  // namespace

std::string SheetFlowState::encode() const {
  BinaryOut o;
  o.put(step), o.put(half_index), o.put(next_profile), o.put(q_prev);
  put_cycle(o, half);
  put_cycle(o, period);
  o.put(static_cast<std::uint64_t>(cycles.size()));
  for (const auto& c : cycles) put_cycle(o, c);
  return o.bytes();
}

SheetFlowState SheetFlowState::decode(const std::string& bytes) {
  BinaryIn in(bytes, "sheet-flow state in the checkpoint");
  SheetFlowState s;
  in.get(s.step), in.get(s.half_index), in.get(s.next_profile), in.get(s.q_prev);
  s.half = get_cycle(in);
  s.period = get_cycle(in);
  const auto n = in.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < n; ++k) s.cycles.push_back(get_cycle(in));
  if (!in.at_end()) throw std::runtime_error("sheet-flow state in the checkpoint: trailing bytes (corrupt?)");
  return s;
}

SheetFlowResult run_sheet_flow(Simulation& sim, const SheetFlowSettings& s, SheetFlowSink& sink, Progress* progress,
                               const SheetFlowControl& control) {
  FluidCoupling* fluid = sim.fluid();
  if (!fluid) throw std::invalid_argument("the sheet-flow experiment needs a [fluid]");
  const auto start_wall = std::chrono::steady_clock::now();
  const double dt = sim.options().dt;
  const double T = s.period_s;
  double forcing_start = 0.0;
  SheetFlowState st;
  if (control.resume) {
    // The Simulation was restored exactly, forces and forcing start included: no refresh.
    st = *control.resume;
    forcing_start = fluid->free_stream().start_s();
  } else {
    forcing_start = sim.world().time + s.settle_s;
    fluid->start_forcing_at(forcing_start);
    sim.refresh_forces();
  }
  const double t0 = forcing_start - s.settle_s;
  const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(s.output_interval_s / dt)));
  const auto settle_steps = static_cast<std::uint64_t>(std::llround(s.settle_s / dt));
  const auto forcing_steps = static_cast<std::uint64_t>(std::llround(static_cast<double>(s.periods) * T / dt));
  const std::uint64_t total_steps = settle_steps + forcing_steps;
  const auto stop_step = control.stop_at_s > 0.0
                             ? std::min(total_steps, static_cast<std::uint64_t>(std::llround(control.stop_at_s / dt)))
                             : total_steps;
  // q(t), kept by the engine at the end of every step (summed by each thread over its own bodies).
  sim.keep_solid_volume_flux();
  const auto rate = [&]() { return transport_rate_m2_per_s(sim.solid_volume_flux(), sim.world().box); };
  const auto sample = [&]() {
    FluxSample f;
    f.time_s = sim.world().time;
    f.phase = (f.time_s - forcing_start) / T;
    f.free_stream_m_per_s = fluid->free_stream().velocity_m_per_s(f.time_s);
    f.transport_rate_m2_per_s = rate();
    f.levels = bed_levels(sim.world(), s.levels, f.free_stream_m_per_s, s.velocity_scale_m_per_s);
    sink.flux(sim, f);
  };
  // Half cycle h = 0, 1, 2, ... spans [h T/2, (h + 1) T/2) after the forcing start.
  const auto open = [&](CycleRecord& c, std::size_t p, const char* part, double start) {
    c = CycleRecord{};
    c.period = p;
    c.part = part;
    c.start_s = start;
    c.scored = p >= s.discarded_periods;
  };
  if (!control.resume) {
    st.q_prev = rate();
    sample();
    open(st.half, 0, "first_half", forcing_start);
    open(st.period, 0, "period", forcing_start);
  }

  SheetFlowResult r;
  r.forcing_start_s = forcing_start;
  const std::uint64_t first_step = st.step;
  CheckpointSchedule schedule(control.checkpoint_every, st.step);
  const bool checkpointing = control.encode_checkpoint && control.save_checkpoint;
  std::string sound;  // the checkpoint of the latest state that passed the guards
  if (checkpointing) sound = control.encode_checkpoint(st);
  const std::size_t phases = s.profile_phases;
  bool stopped = false;
  while (st.step < stop_step && !stopped) {
    sim.step();
    const std::uint64_t done = ++st.step;
    const bool forcing = done > settle_steps;
    if (done == settle_steps) st.q_prev = rate();
    if (forcing) {
      const std::uint64_t k = done - settle_steps;  // forcing steps done
      const double q = rate();
      const double dq = 0.5 * (q + st.q_prev) * dt;
      st.q_prev = q;
      st.half.transport_m2 += dq;
      st.period.transport_m2 += dq;
      for (CycleRecord* c : {&st.half, &st.period})
        if (std::abs(q) > std::abs(c->peak_rate_m2_per_s)) c->peak_rate_m2_per_s = q;
      const double t_rel = static_cast<double>(k) * dt;  // exact multiples of dt, not accumulated time
      // Profiles at phases j / phases of every scored period.
      while (phases > 0) {
        const std::size_t p = st.next_profile / phases, j = st.next_profile % phases;
        const double at = (static_cast<double>(p) + static_cast<double>(j) / static_cast<double>(phases)) * T;
        if (p >= s.periods || t_rel + 0.5 * dt < at) break;
        if (p >= s.discarded_periods) sink.profile(sim, p, static_cast<double>(j) / static_cast<double>(phases));
        ++st.next_profile;
      }
      const bool last = k == forcing_steps;
      const auto h = static_cast<std::size_t>(std::floor((t_rel + 0.5 * dt) / (0.5 * T)));
      if (h > st.half_index || last) {
        st.half.end_s = sim.world().time;
        st.cycles.push_back(st.half);
        sink.cycle(st.half);
        if (st.half_index % 2 == 1 || last) {
          st.period.end_s = sim.world().time;
          st.cycles.push_back(st.period);
          sink.cycle(st.period);
          open(st.period, (st.half_index + 1) / 2, "period", sim.world().time);
        }
        st.half_index = h;
        open(st.half, h / 2, h % 2 == 0 ? "first_half" : "second_half", sim.world().time);
      }
    }
    const bool output = done % every == 0 || done == total_steps;
    const bool stopping = (done == stop_step && stop_step < total_steps) ||
                          (output && done < total_steps && control.stop_requested && control.stop_requested());
    if (output) {
      check_state(sim, control, sound);
      sample();
      if (progress) progress->update(sim.world().time - t0, done);
    }
    if (stopping) check_state(sim, control, sound);
    if (checkpointing && (output || stopping)) {
      sound = control.encode_checkpoint(st);
      if ((output && done < total_steps && schedule.due(done)) || stopping) {
        control.save_checkpoint(sound);
        schedule.restart(done);
      }
    }
    stopped = stopping;
  }
  if (progress) progress->finish(sim.world().time - t0, st.step);
  r.finished = st.step == total_steps;
  r.cycles = st.cycles;
  r.steps = st.step - first_step;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_wall).count();
  return r;
}

}  // namespace sheetflow
