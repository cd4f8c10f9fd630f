// The sheet-flow experiment (SPEC §7, paper figures 4-5): settle a bed in still water, drive it with wave
// periods, and integrate the transport rate over every half cycle and period. Reports through a sink; it
// writes nothing itself.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "sheetflow/engine/observer.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/progress.hpp"
#include "sheetflow/protocols/bed_measures.hpp"

namespace sheetflow {

struct SheetFlowSettings {
  double period_s = 4.64;             // wave period T
  double velocity_scale_m_per_s = 1.18;  // U, for thresholds only
  double settle_s = 0.5;
  std::size_t periods = 5;
  std::size_t discarded_periods = 1;
  std::size_t profile_phases = 8;
  double output_interval_s = 0.02;
  BedLevelSettings levels;
};

struct FluxSample {
  double time_s = 0.0;
  double phase = 0.0;             // (t − forcing start) / T; negative while settling
  double free_stream_m_per_s = 0.0;
  double transport_rate_m2_per_s = 0.0;
  BedLevels levels;
};

// One half cycle (the first half of a period is the positive one for U∞ = U sin ωt) or a whole period.
struct CycleRecord {
  std::size_t period = 0;          // 0-based, from the start of the forcing
  std::string part;                // "first_half", "second_half" or "period"
  double start_s = 0.0, end_s = 0.0;
  double transport_m2 = 0.0;       // Q = ∫ q dt over it (m², volume per unit width)
  double peak_rate_m2_per_s = 0.0; // largest |q| in it, with its sign
  bool scored = false;             // not among the discarded periods
};

class SheetFlowSink {
 public:
  virtual ~SheetFlowSink() = default;
  virtual void flux(const Simulation& sim, const FluxSample& sample) = 0;
  virtual void profile(const Simulation& sim, std::size_t period, double phase_in_period) = 0;
  virtual void cycle(const CycleRecord& record) = 0;
};

struct SheetFlowResult {
  std::vector<CycleRecord> cycles;
  std::uint64_t steps = 0;
  double wall_seconds = 0.0;
  double forcing_start_s = 0.0;
};

// Runs settle_s in still water, then `periods` wave periods. q is integrated every step (trapezoid rule);
// flux samples go to the sink every output interval, profiles at profile_phases phases of every scored
// period, cycle records as each half cycle and period ends. Throws std::runtime_error if the state turns
// non-finite (naming the body) or if a grain leaves through the floor.
SheetFlowResult run_sheet_flow(Simulation& sim, const SheetFlowSettings& s, SheetFlowSink& sink, Progress* progress);

}  // namespace sheetflow
