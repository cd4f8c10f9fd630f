// Tilting-bed protocol: plain fine steps, or coarse bracketing then fine steps from the saved stable state.
#include "sheetflow/protocols/tilt.hpp"

#include <optional>

#include "sheetflow/io/binary_stream.hpp"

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
    if (const auto bad = find_unsound_state(sim)) throw std::runtime_error(*bad);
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
  const bool repose = phase == HoldRecord::Phase::repose && s_.repose_displacement_m > 0.0;
  h.moved = h.mean_displacement_m > (repose ? s_.repose_displacement_m : s_.failure_displacement_m);
  r.holds.push_back(h);
  if (on_hold) on_hold(h);
  return h.moved;
}

std::string TiltProgress::encode() const {
  BinaryOut o;
  o.put(static_cast<std::uint8_t>(stage)), o.put(static_cast<std::int64_t>(k)), o.put(from_deg), o.put(last_stable_deg);
  const TiltResult& r = result;
  o.put(r.critical_deg), o.put(r.failure_deg), o.put(r.repose_deg), o.put(static_cast<std::uint8_t>(r.failed));
  o.put(static_cast<std::uint64_t>(r.holds.size()));
  for (const HoldRecord& h : r.holds) {
    o.put(static_cast<std::uint8_t>(h.phase)), o.put(h.angle_deg), o.put(h.mean_displacement_m);
    o.put(static_cast<std::uint8_t>(h.moved)), o.put(h.held_s), o.put(h.rest_at_s);
  }
  return o.bytes();
}

TiltProgress TiltProgress::decode(const std::string& bytes) {
  BinaryIn in(bytes, "tilt protocol state in the checkpoint");
  TiltProgress p;
  const auto stage = in.get<std::uint8_t>();
  if (stage > static_cast<std::uint8_t>(Stage::done)) throw std::runtime_error("tilt protocol state: bad stage (corrupt?)");
  p.stage = static_cast<Stage>(stage);
  p.k = static_cast<int>(in.get<std::int64_t>());
  in.get(p.from_deg), in.get(p.last_stable_deg);
  TiltResult& r = p.result;
  in.get(r.critical_deg), in.get(r.failure_deg), in.get(r.repose_deg);
  r.failed = in.get<std::uint8_t>() != 0;
  const auto n = in.get<std::uint64_t>();
  if (n > bytes.size()) throw std::runtime_error("tilt protocol state: bad hold count (corrupt?)");
  for (std::uint64_t i = 0; i < n; ++i) {
    HoldRecord h;
    h.phase = static_cast<HoldRecord::Phase>(in.get<std::uint8_t>());
    in.get(h.angle_deg), in.get(h.mean_displacement_m);
    h.moved = in.get<std::uint8_t>() != 0;
    in.get(h.held_s), in.get(h.rest_at_s);
    r.holds.push_back(h);
  }
  if (!in.at_end()) throw std::runtime_error("tilt protocol state: trailing bytes (corrupt?)");
  return p;
}

double critical_deg_at_threshold(const TiltResult& r, const TiltSettings& s, double threshold_m) {
  for (const HoldRecord& h : r.holds) {
    if (h.phase != HoldRecord::Phase::refine || !(h.mean_displacement_m > threshold_m)) continue;
    const double last = h.angle_deg - s.step_deg;  // as the protocol computes it on failure
    return last >= s.start_deg - 1e-9 ? last : std::numeric_limits<double>::quiet_NaN();
  }
  return std::numeric_limits<double>::quiet_NaN();
}

TiltResult TiltProtocol::run(Simulation& sim, const HoldCallback& on_hold) const {
  TiltResult r;
  run(sim, r, on_hold, TiltControl{});
  return r;
}

// One hold per pass of the loop; the stages follow each other as in SPEC §6: bracket with coarse steps
// (if set) keeping the last stable state, refine in fine steps from it, then step back to the repose angle.
bool TiltProtocol::run(Simulation& sim, TiltResult& result, const HoldCallback& on_hold, const TiltControl& c) const {
  using Stage = TiltProgress::Stage;
  TiltProgress p;
  std::optional<Simulation> stable;
  if (c.resume) {
    p = *c.resume;
    if (p.stage == Stage::bracket) {
      if (!c.resume_stable) throw std::invalid_argument("resuming a bracket needs its stable state");
      stable.emplace(std::move(*c.resume_stable));
    }
  } else if (s_.coarse_step_deg > 0.0) {
    p.stage = Stage::bracket;
    p.k = 0;
    p.last_stable_deg = s_.start_deg - s_.coarse_step_deg;
    stable.emplace(sim);
  } else {
    p.stage = Stage::refine;
    p.k = 1;
    p.from_deg = s_.start_deg - s_.step_deg;
  }
  TiltResult& r = p.result;
  const bool checkpointing = c.encode && c.save;
  std::string sound;  // the checkpoint of the latest state that passed the guards
  const auto keep_sound = [&]() {
    if (checkpointing) sound = c.encode(p, stable ? &*stable : nullptr);
  };
  keep_sound();
  try {
    run_stages(sim, p, stable, on_hold, c, keep_sound, sound);
  } catch (...) {
    if (checkpointing) c.save(sound);  // the final checkpoint: the last sound state
    throw;
  }
  result = r;
  return p.stage == Stage::done;
}

void TiltProtocol::run_stages(Simulation& sim, TiltProgress& p, std::optional<Simulation>& stable,
                              const HoldCallback& on_hold, const TiltControl& c,
                              const std::function<void()>& keep_sound, const std::string& sound) const {
  using Stage = TiltProgress::Stage;
  TiltResult& r = p.result;
  while (p.stage != Stage::done) {
    if (p.stage == Stage::bracket) {
      const double angle = s_.start_deg + p.k * s_.coarse_step_deg;
      const bool beyond = angle > s_.max_deg + 1e-9;
      if (!beyond && !hold_at(sim, angle, HoldRecord::Phase::bracket, r, on_hold)) {
        p.last_stable_deg = angle;
        *stable = sim;
        ++p.k;
      } else {
        // Refine from the last stable state; if the very first coarse hold failed, from start_deg upwards.
        p.from_deg = std::max(p.last_stable_deg, s_.start_deg - s_.step_deg);
        sim = std::move(*stable);
        stable.reset();
        p.stage = Stage::refine;
        p.k = 1;
        if (beyond) continue;  // no hold in this pass: nothing new to save
      }
    } else if (p.stage == Stage::refine) {
      // Angles as from + k * step (not repeated additions), so they are exact multiples of the step.
      const double angle = p.from_deg + p.k * s_.step_deg;
      if (angle > s_.max_deg + 1e-9) {
        p.stage = Stage::done;
        break;
      }
      if (hold_at(sim, angle, HoldRecord::Phase::refine, r, on_hold)) {
        r.failed = true;
        r.failure_deg = angle;
        // No critical angle when not even the first angle held (the bed was not stable when the tilt began).
        const double last = angle - s_.step_deg;
        r.critical_deg = last >= s_.start_deg - 1e-9 ? last : std::numeric_limits<double>::quiet_NaN();
        p.stage = Stage::repose;
        p.k = 1;
        if (s_.repose_step_deg <= 0.0) p.stage = Stage::done;
      } else {
        ++p.k;
      }
    } else {  // repose: step back until a hold stays below the threshold
      const double angle = r.failure_deg - p.k * s_.repose_step_deg;
      if (angle < -1e-9) {
        r.repose_deg = 0.0;
        p.stage = Stage::done;
        break;
      }
      if (!hold_at(sim, angle, HoldRecord::Phase::repose, r, on_hold)) {
        r.repose_deg = angle;
        p.stage = Stage::done;
      } else {
        ++p.k;
      }
    }
    if (p.stage == Stage::done) break;
    keep_sound();
    const bool stop = c.stop_requested && c.stop_requested();
    if (c.save && !sound.empty() && (stop || (c.save_due && c.save_due()))) c.save(sound);
    if (stop) return;
  }
}

}  // namespace sheetflow
