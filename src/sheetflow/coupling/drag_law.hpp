// Drag on a grain from the fluid (paper eqs. 2.10-2.11, SPEC §5): the equivalent sphere's empirical drag law
// with the concentration correction c*.
#pragma once

#include <cmath>
#include <numbers>

#include "sheetflow/math/vec3.hpp"

namespace sheetflow {

// c* = (1 − c − c²/3)^(−5/2) (eq. 2.11, as printed); c the slab's solid concentration. Finite for c below
// the root c = (√21 − 3)/2 ≈ 0.791 of 1 − c − c²/3; the coupling caps c below it.
inline double concentration_correction(double c) { return std::pow(1.0 - c - c * c / 3.0, -2.5); }

// C_D* = c*(24/Re + 4/√Re + 0.4) (eq. 2.10).
inline double drag_coefficient(double reynolds, double c) {
  return concentration_correction(c) * (24.0 / reynolds + 4.0 / std::sqrt(reynolds) + 0.4);
}

// β (kg/s) in F_drag = β (u − u_s), from ½ ρ C_D* A |w| w with A = π d_n²/4, Re = |w| d_n / ν. Written as
// ½ ρ A c* (24 ν/d_n + 4 √(ν |w| / d_n) + 0.4 |w|) so that it stays finite as the slip speed |w| → 0.
// `correction` is c* of the grain's slab (computed once per slab).
inline double drag_factor_with_correction(double slip_speed_m_per_s, double d_n_m, double correction,
                                          double rho_kg_per_m3, double nu_m2_per_s) {
  const double area = 0.25 * std::numbers::pi * d_n_m * d_n_m;
  const double per_speed = 24.0 * nu_m2_per_s / d_n_m + 4.0 * std::sqrt(nu_m2_per_s * slip_speed_m_per_s / d_n_m) +
                           0.4 * slip_speed_m_per_s;
  return 0.5 * rho_kg_per_m3 * area * correction * per_speed;
}

// drag_factor_with_correction of one grain of volume-equivalent diameter d_n, with its constants worked out
// once: β = c* (stokes + intermediate √|w| + quadratic |w|), one square root and no division per step.
struct GrainDrag {
  double stokes = 0.0;        // ½ ρ A 24 ν / d_n, kg/s
  double intermediate = 0.0;  // ½ ρ A 4 √(ν / d_n), kg/(m^0.5 s^0.5)
  double quadratic = 0.0;     // ½ ρ A 0.4, kg/m
  GrainDrag() = default;
  GrainDrag(double d_n_m, double rho_kg_per_m3, double nu_m2_per_s) {
    const double half_rho_area = 0.5 * rho_kg_per_m3 * 0.25 * std::numbers::pi * d_n_m * d_n_m;
    stokes = half_rho_area * 24.0 * nu_m2_per_s / d_n_m;
    intermediate = half_rho_area * 4.0 * std::sqrt(nu_m2_per_s / d_n_m);
    quadratic = half_rho_area * 0.4;
  }
  double factor(double slip_speed_m_per_s, double correction) const {
    // Written out with mul_add (fused where the build's target has it), in the pattern the compiler had fused:
    // the same bits in every build and in the AVX-512 form of the first fluid pass.
    return correction *
           mul_add(slip_speed_m_per_s, quadratic, mul_add(intermediate, std::sqrt(slip_speed_m_per_s), stokes));
  }
};

// The same at slab concentration c.
inline double drag_factor(double slip_speed_m_per_s, double d_n_m, double c, double rho_kg_per_m3,
                          double nu_m2_per_s) {
  return drag_factor_with_correction(slip_speed_m_per_s, d_n_m, concentration_correction(c), rho_kg_per_m3,
                                     nu_m2_per_s);
}

}  // namespace sheetflow
