// Saves and loads the full body state (final_state.csv), so that a settled bed can start other cases.
#pragma once

#include <string>
#include <vector>

#include "sheetflow/world/world.hpp"

namespace sheetflow {

// One body as stored: its shape, density, whether fixed, and its kinematic state.
struct BodyRecord {
  double r1_m = 0.0, r2_m = 0.0, gamma2_rad = 0.0, density_kg_per_m3 = 0.0;
  bool frozen = false;
  Vec3 position_m{}, velocity_m_per_s{}, angular_velocity_rad_per_s{};
  Quat orientation{};
  // Angular momentum (kg m^2/s) as the integrator carries it (Bodies: the world frame for a body with
  // I1 = I2, every grain; the body frame otherwise), from which the angular velocity is derived; storing it makes a restored
  // state exact.
  Vec3 angular_momentum{};
  // Read from a format-v2 file, which held every body's angular momentum in its body frame.
  bool angular_momentum_in_body_frame = false;
};

struct StateFile {
  Box box;
  double time_s = 0.0;
  std::vector<BodyRecord> bodies;
};

std::vector<BodyRecord> body_records(const World& world);
// Text CSV (format v3; v2 is still read) with 17 significant digits (exact round trip); written atomically.
void write_state_file(const std::string& path, const World& world);
// Throws std::runtime_error naming the file and line of
// anything malformed.
StateFile read_state_file(const std::string& path);

}  // namespace sheetflow
