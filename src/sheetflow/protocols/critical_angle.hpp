// The critical-angle experiment (SPEC §6, paper figure 3): for each shape and seed, settle a bed and tilt it.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "sheetflow/io/case_spec.hpp"
#include "sheetflow/protocols/checkpoint_schedule.hpp"
#include "sheetflow/protocols/tilt.hpp"
#include "sheetflow/shape/composite_shape.hpp"

namespace sheetflow {

struct CriticalAngleJob {
  std::size_t shape_index = 0;  // index into the product gamma2 x r2_over_r1
  double r2_over_r1 = 0.5;
  double gamma2_rad = 0.0;      // 0: sphere
  std::uint64_t seed = 1;
  std::size_t repeat = 0;
  std::string name() const;     // e.g. "ratio0.5_gamma0.625pi_seed3"
};

// Every (shape, repeat) of the case's [critical_angle] table; seeds are seed, seed + 1, ... per shape.
std::vector<CriticalAngleJob> critical_angle_jobs(const CaseSpec& spec);

// The case of one job: the single grain group given the job's shape, and the job's seed.
CaseSpec case_for_job(const CaseSpec& spec, const CriticalAngleJob& job);

struct CriticalAngleOutcome {
  CriticalAngleJob job;
  TiltResult tilt;
  // Plain protocol: the critical angle by the stricter slip_displacement criterion (critical_deg_at_threshold);
  // NaN for the bracket protocol.
  double slip_deg = std::numeric_limits<double>::quiet_NaN();
  double d_n_m = 0.0;  // volume-equivalent diameter of the grains
  ShapeFactors factors;
  double wall_seconds = 0.0;
  std::uint64_t steps = 0;
  bool finished = true;
};

TiltSettings tilt_settings(const CriticalAngleSpec& a, double d_n_m);

// Checkpointing one job: during the settling (at 1/100 of it) and between holds. The bytes handed to
// `save` are a whole checkpoint (io/checkpoint.hpp: the bed, the protocol's stage and, while bracketing, the
// stable state); `resume` takes such bytes back.
struct CriticalAngleControl {
  const std::string* resume = nullptr;
  CheckpointEvery every;
  std::function<void(const std::string& checkpoint)> save;
  std::function<bool()> stop_requested;  // true: save and stop at the next chance
};

// Builds, settles (settle_s under vertical gravity) and tilts the bed of one job. `finished` is false in
// the outcome if it stopped on control.stop_requested.
CriticalAngleOutcome run_critical_angle_job(const CaseSpec& spec, const CriticalAngleJob& job,
                                            const HoldCallback& on_hold = {}, const CriticalAngleControl& control = {});

}  // namespace sheetflow
