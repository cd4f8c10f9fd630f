// Shows that the laminar column (no grains, ν_t = 0) reproduces Stokes' second problem, an oscillating pressure
// gradient over a no-slip wall (SPEC §4 validation), and that its error falls at second order in the slab
// thickness, as the half-cell wall distance promises.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <numbers>
#include <vector>

#include "sheetflow/fluid/fluid_column.hpp"
#include "sheetflow/fluid/free_stream.hpp"

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double U = 1.18, T = 4.64, nu = 1.0e-6;  // King (1991) forcing, water
const double omega = 2.0 * pi / T;
const double delta = std::sqrt(2.0 * nu / omega);  // Stokes-layer thickness, 1.215 mm

// Closed form for G = Uω cos ωt: u(z, t) = U [sin ωt − e^{−z/δ} sin(ωt − z/δ)].
double stokes_velocity(double z, double t) {
  return U * (std::sin(omega * t) - std::exp(-z / delta) * std::sin(omega * t - z / delta));
}

// Profiles u_k(t) at `samples` equally spaced times of the last of `periods` periods, for slabs of δ/slabs_per_delta
// in a column `column_deltas` δ tall, `steps_per_period` backward-Euler steps a period (a multiple of samples).
// Starts from rest, or from the closed form at t = 0 (no start-up transient, so only the discretisation
// error remains).
std::vector<std::vector<double>> last_period(int slabs_per_delta, int column_deltas, int steps_per_period, int periods,
                                             int samples, bool from_closed_form) {
  FluidColumnSettings s;
  s.slabs = static_cast<std::size_t>(slabs_per_delta * column_deltas);
  s.slab_thickness_m = delta / slabs_per_delta;
  s.kinematic_viscosity_m2_per_s = nu;
  s.mixing_length = false;
  FluidColumn f(s);
  if (from_closed_form) {
    for (std::size_t k = 0; k < f.slabs(); ++k) f.velocity()[k] = stokes_velocity(f.slab_centre_m(k), 0.0);
  }
  const FreeStream forcing = FreeStream::sine(U, T);
  const double dt = T / steps_per_period;
  const int every = steps_per_period / samples;
  std::vector<std::vector<double>> out;
  for (int n = 0; n < periods * steps_per_period; ++n) {
    const double t = n * dt;
    // G = Uω cos ωt averaged over the step, so the far field follows U sin ωt exactly.
    f.advance(dt, forcing.mean_acceleration_m_per_s2(t, t + dt), {});
    if (n >= (periods - 1) * steps_per_period && (n + 1) % every == 0) {
      out.emplace_back(f.velocity().begin(), f.velocity().end());
    }
  }
  return out;
}

// max over the sampled phases and the slab centres of |u − u_exact| / U, for profiles from last_period.
double max_relative_error(const std::vector<std::vector<double>>& profiles, int slabs_per_delta, int periods) {
  const double dz = delta / slabs_per_delta;
  double worst = 0.0;
  for (std::size_t m = 0; m < profiles.size(); ++m) {
    const double t = (periods - 1) * T + static_cast<double>(m + 1) * T / static_cast<double>(profiles.size());
    for (std::size_t k = 0; k < profiles[m].size(); ++k) {
      worst = std::max(worst, std::abs(profiles[m][k] - stokes_velocity((static_cast<double>(k) + 0.5) * dz, t)) / U);
    }
  }
  return worst;
}

TEST(StokesSecondProblem, ColumnStartedFromRestSettlesOntoTheClosedFormWithinOnePercent) {
  // 30 δ tall, δ/8 slabs (0.36 % U of discretisation error, see below), 2000 steps a period, compared over
  // the tenth period. The start from rest differs from the closed form by −u(z, 0), which diffuses away from
  // the wall like a heat dipole whose peak decays only as 1/t: the error is 0.77 % U over the sixth period,
  // 0.43 % over the tenth.
  const int per_delta = 8, periods = 10;
  const double error = max_relative_error(last_period(per_delta, 30, 2000, periods, 200, false), per_delta, periods);
  std::printf("Stokes from rest, dz = delta/8, dt = T/2000, period %d: max |u - u_exact| / U = %.3e\n", periods, error);
  EXPECT_LT(error, 0.01);
}

TEST(StokesSecondProblem, ErrorFallsAtSecondOrderInSlabThickness) {
  // Backward Euler's O(dt) error is removed by Richardson extrapolation 2 u(dt/2) − u(dt); dt = T/4000 and
  // T/8000 leave an O(dt²) remainder far below the spatial error. Started on the closed form, third period.
  const int periods = 3, samples = 200;
  std::vector<double> errors;
  std::printf("Stokes second problem, column 16 delta, Richardson in dt (T/4000, T/8000):\n");
  std::printf("  dz/delta   dz (mm)    max err/U   Euler-only err/U   observed order\n");
  for (const int per_delta : {4, 8, 16, 32}) {
    const auto coarse = last_period(per_delta, 16, 4000, periods, samples, true);
    auto fine = last_period(per_delta, 16, 8000, periods, samples, true);
    const double euler_error = max_relative_error(fine, per_delta, periods);
    for (std::size_t m = 0; m < fine.size(); ++m) {
      for (std::size_t k = 0; k < fine[m].size(); ++k) fine[m][k] = 2.0 * fine[m][k] - coarse[m][k];
    }
    errors.push_back(max_relative_error(fine, per_delta, periods));
    std::printf("  1/%-7d  %.5f    %.3e    %.3e", per_delta, delta / per_delta * 1e3, errors.back(), euler_error);
    if (errors.size() > 1) std::printf("          %.2f", std::log2(errors[errors.size() - 2] / errors.back()));
    std::printf("\n");
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    EXPECT_GT(std::log2(errors[i - 1] / errors[i]), 1.8) << "refinement " << i;
  }
}

}  // namespace
}  // namespace sheetflow
