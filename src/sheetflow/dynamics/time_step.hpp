// Contact duration of the linear spring-dashpot and the time step derived from it (SPEC §3).
#pragma once

#include <optional>
#include <string>

#include "sheetflow/world/world.hpp"

namespace sheetflow {

// Damping ratio beta of the repulsive-only linear spring-dashpot that rebounds with restitution e in (0, 1]
// (gamma_n = 2 beta sqrt(m* k_n)). Not the textbook -ln e / sqrt(pi^2 + ln^2 e): that is the unclamped
// oscillator's, with which max(0, .) rebounds ~10 % too fast at e = 0.5 (see time_step.cpp).
double damping_factor(double restitution);

// t_c = pi / sqrt(k_n/m* - (gamma_n / 2 m*)^2) (s) for a pair of reduced mass m* (kg).
double contact_duration(double normal_stiffness_N_per_m, double restitution, double reduced_mass_kg);

// Reduced mass of the lightest pair of mobile bodies (two lightest); a single body against a wall
// has m* = its mass. Throws if there is no mobile body.
double lightest_pair_reduced_mass(const Bodies& bodies);

struct TimeStepChoice {
  double dt = 0.0;               // s
  double contact_duration = 0.0; // s
  double steps_per_contact() const { return contact_duration / dt; }
};

// dt = t_c / steps_per_contact, or the user's dt; refuses dt > t_c/10 with a message naming `dt_key`.
TimeStepChoice choose_time_step(double contact_duration_s, double steps_per_contact, std::optional<double> user_dt_s,
                                const std::string& dt_key = "time.dt_s");

}  // namespace sheetflow
