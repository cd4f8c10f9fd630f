// The sheet-flow experiment (SPEC §7, paper figures 4-5): settle a bed in still water, drive it with wave
// periods, and integrate the transport rate over every half cycle and period. Reports through a sink; it
// writes nothing itself.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "sheetflow/engine/observer.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/progress.hpp"
#include "sheetflow/protocols/bed_measures.hpp"
#include "sheetflow/protocols/checkpoint_schedule.hpp"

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

// The protocol's own progress: with a checkpoint of the Simulation, all a run needs to continue exactly.
struct SheetFlowState {
  std::uint64_t step = 0;          // steps done since the run began (settling included)
  std::uint64_t half_index = 0, next_profile = 0;
  double q_prev = 0.0;             // q after the last step, for the trapezoid rule
  CycleRecord half, period;        // the half cycle and period in progress
  std::vector<CycleRecord> cycles; // finished ones
  std::string encode() const;
  static SheetFlowState decode(const std::string& bytes);  // throws std::runtime_error if corrupt
};

// Stopping early and checkpointing. `checkpoint` is called (at an output time) as checkpoint_every says,
// and when the run stops at stop_at_s of simulated time since it began or on stop_requested.
struct SheetFlowControl {
  const SheetFlowState* resume = nullptr;  // continue from this state (the Simulation restored with it)
  double stop_at_s = 0.0;                  // 0: run to the end
  CheckpointEvery checkpoint_every;        // steps and/or wall-clock seconds; none: only at a stop
  // `encode_checkpoint` gives the checkpoint of the current state (called at the start and at every output
  // time that passed the run-time guards); `save_checkpoint` writes one. A guard stop saves the last sound
  // state's checkpoint before it throws: the final checkpoint is at most one output interval old.
  std::function<std::string(const SheetFlowState&)> encode_checkpoint;
  std::function<void(const std::string& checkpoint)> save_checkpoint;
  // Polled at every output time: true stops the run there with a checkpoint (SIGINT, SIGTERM).
  std::function<bool()> stop_requested;
};

struct SheetFlowResult {
  std::vector<CycleRecord> cycles;
  std::uint64_t steps = 0;         // done by this call
  double wall_seconds = 0.0;
  double forcing_start_s = 0.0;
  bool finished = false;           // false: stopped at stop_at_s
};

// Runs settle_s in still water, then `periods` wave periods. q is integrated every step (trapezoid rule);
// flux samples go to the sink every output interval, profiles at profile_phases phases of every scored
// period, cycle records as each half cycle and period ends. Throws std::runtime_error if the state turns
// non-finite (naming the body) or if a grain leaves through the floor.
SheetFlowResult run_sheet_flow(Simulation& sim, const SheetFlowSettings& s, SheetFlowSink& sink, Progress* progress,
                               const SheetFlowControl& control = {});

}  // namespace sheetflow
