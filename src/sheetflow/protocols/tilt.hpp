// The tilting-bed protocol (SPEC §6): gravity turned about y in steps, each held, until the bed fails.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <limits>
#include <optional>
#include <vector>

#include "sheetflow/engine/simulation.hpp"

namespace sheetflow {

struct TiltSettings {
  double step_deg = 0.1;          // fine step
  double hold_s = 1.0;            // hold at each angle
  double coarse_step_deg = 0.0;   // bracketing step; 0 = plain protocol
  double start_deg = 0.0;
  double max_deg = 60.0;
  double failure_displacement_m = 0.0;  // mean down-slope displacement of mobile bodies in one hold
  double repose_step_deg = 0.1;   // 0: no repose measurement
  // Stepping back, motion has stopped once a hold moves no more than this (m); 0: the failure threshold.
  double repose_displacement_m = 0.0;
  double check_interval_s = 0.01; // displacement bookkeeping interval (bodies move < L/2 in it)
  // The bed is at rest when no mobile body's centre moved more than rest_speed_m_per_s * interval in each
  // of two consecutive check intervals. 0: never tested.
  double rest_speed_m_per_s = 0.0;
  bool end_hold_at_rest = false;  // end a hold once the bed is at rest (and min_hold_s has passed)
  double min_hold_s = 0.1;
};

struct HoldRecord {
  enum class Phase { bracket, refine, repose };
  Phase phase = Phase::refine;
  double angle_deg = 0.0;
  double mean_displacement_m = 0.0;  // down-slope (+x), over the hold
  bool moved = false;                // mean displacement above the failure threshold
  double held_s = 0.0;               // simulated time of the hold (shorter than hold_s if it ended at rest)
  double rest_at_s = std::numeric_limits<double>::quiet_NaN();  // first time in the hold the bed was at rest
};

struct TiltResult {
  double critical_deg = std::numeric_limits<double>::quiet_NaN();  // last stable angle (NaN: none held)
  double failure_deg = std::numeric_limits<double>::quiet_NaN();   // first angle that failed
  double repose_deg = std::numeric_limits<double>::quiet_NaN();    // angle at which motion stopped
  bool failed = false;
  std::vector<HoldRecord> holds;
};

using HoldCallback = std::function<void(const HoldRecord&)>;

// The critical angle the plain protocol would have returned with failure_displacement_m = threshold_m, read
// from a plain run with a looser (or the same) threshold: a run's holds do not depend on its threshold until
// the first one above it, so the first refine hold above threshold_m is that run's failure exactly. NaN if no
// hold exceeded it, or if the very first one did (as TiltResult::critical_deg).
double critical_deg_at_threshold(const TiltResult& r, const TiltSettings& s, double threshold_m);

// Gravity of magnitude g_m_per_s2 turned by angle in the x-z plane (about -y) so that its x component is
// positive: the bed falls towards +x (down-slope).
void set_tilt(World& world, double g_m_per_s2, double angle_deg);

struct HoldMeasure {
  double mean_displacement_m = 0.0;
  double held_s = 0.0;
  double rest_at_s = std::numeric_limits<double>::quiet_NaN();
};

// Runs hold_s at the current gravity (or less, see TiltSettings::end_hold_at_rest); measures the mean x
// displacement of mobile bodies (m), accumulated from minimum-image increments every check interval so
// that periodic wrapping is not lost. Throws std::runtime_error (naming the body) if the state turns
// non-finite.
HoldMeasure hold_and_measure(Simulation& sim, const TiltSettings& s);

// Where the protocol stands between two holds: with the Simulation (and, while bracketing, the saved stable
// state) all a run needs to continue exactly.
struct TiltProgress {
  enum class Stage : std::uint8_t { bracket, refine, repose, done };
  Stage stage = Stage::refine;
  int k = 1;                    // index of the next hold in the stage
  double from_deg = 0.0;        // refine: angles from_deg + k step
  double last_stable_deg = 0.0; // bracket: the last coarse angle that held
  TiltResult result;
  std::string encode() const;
  static TiltProgress decode(const std::string& bytes);  // throws std::runtime_error if corrupt
};

// Checkpointing between holds. `save` gets the progress and, while bracketing, the stable state.
struct TiltControl {
  const TiltProgress* resume = nullptr;  // continue from here (the Simulation restored with it)
  Simulation* resume_stable = nullptr;   // bracketing: the restored stable state (moved from)
  std::function<bool()> save_due;        // asked after every hold
  // The checkpoint of the current state (at the start and after every hold that passed the run-time
  // guards), and its writer. A guard stop inside a hold saves the last sound one before it throws.
  std::function<std::string(const TiltProgress&, const Simulation* stable)> encode;
  std::function<void(const std::string& checkpoint)> save;
  std::function<bool()> stop_requested;  // true: save and stop after this hold
};

class TiltProtocol {
 public:
  TiltProtocol(const TiltSettings& settings, double g_m_per_s2) : s_(settings), g_(g_m_per_s2) {}

  // The whole protocol on a settled bed: bracket (if coarse steps are set), refine, repose.
  TiltResult run(Simulation& sim, const HoldCallback& on_hold = {}) const;
  // The same, resumable: returns false if it stopped on control.stop_requested (after saving).
  bool run(Simulation& sim, TiltResult& result, const HoldCallback& on_hold, const TiltControl& control) const;


 private:
  bool hold_at(Simulation& sim, double angle_deg, HoldRecord::Phase phase, TiltResult& result,
               const HoldCallback& on_hold) const;
  // The loop of holds (returns when done or stopped); `keep_sound` refreshes `sound` after a sound hold.
  void run_stages(Simulation& sim, TiltProgress& p, std::optional<Simulation>& stable, const HoldCallback& on_hold,
                  const TiltControl& c, const std::function<void()>& keep_sound, const std::string& sound) const;

  TiltSettings s_;
  double g_;
};

}  // namespace sheetflow
