// critical_angle.csv rows (one per repeat) and summary.json (per shape), written and read back.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sheetflow/protocols/critical_angle.hpp"

namespace sheetflow {

struct CriticalAngleRow {
  double r2_over_r1 = 0.0, gamma2_rad = 0.0;
  std::uint64_t seed = 0;
  double critical_deg = 0.0, failure_deg = 0.0, repose_deg = 0.0;
  double slip_deg = 0.0;  // by the stricter slip criterion (NaN: bracket protocol, or none)
  bool failed = false;
  double d_n_m = 0.0;
  ShapeFactors factors;
  std::size_t holds = 0;
  std::uint64_t steps = 0;
  double wall_seconds = 0.0;
};

CriticalAngleRow to_row(const CriticalAngleOutcome& outcome);
std::string critical_angle_csv_header();
std::string to_csv_line(const CriticalAngleRow& row);
// Reads a file written with the header and rows above, or by versions before the slip column (slip_deg NaN);
// nullopt if absent, throws if malformed.
std::optional<std::vector<CriticalAngleRow>> read_critical_angle_csv(const std::string& path);

// Per-hold log of one repeat: phase, angle, mean down-slope displacement.
std::string holds_csv(const TiltResult& tilt, double d_n_m);

// Per shape (rows grouped by ratio and gamma2, in order of first appearance): n, mean and sample standard
// deviation of the critical, repose and slip angles, and the shape factors.
std::string critical_angle_summary_json(const std::vector<CriticalAngleRow>& rows);

}  // namespace sheetflow
