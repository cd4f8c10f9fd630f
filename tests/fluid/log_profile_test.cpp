// Shows that with turbulence on, a steady pressure gradient over a clear column (l = κ z) gives the logarithmic
// law of the wall (SPEC §4 validation): du/d(ln z) = u*/κ, with u* = sqrt(τ_wall/ρ) = sqrt(G H).
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdio>

#include "sheetflow/fluid/fluid_column.hpp"
#include "sheetflow/fluid/free_stream.hpp"

namespace sheetflow {
namespace {

TEST(LogProfile, SteadyPressureGradientGivesTheLogLawWithKappa) {
  // Open channel 0.2 m deep, G = 0.05 m/s²: u* = sqrt(G H) = 0.1 m/s, ν/u* = 0.01 mm, H⁺ = 2·10⁴. From rest the
  // flow settles in a few times U_bulk H / (2 u*²) ≈ 30 s; 400 s at dt = 0.02 s.
  const double depth = 0.2, kappa = 0.41;
  const FreeStream forcing = FreeStream::steady(0.05);
  FluidColumnSettings s;
  s.slab_thickness_m = 0.2e-3;
  s.slabs = static_cast<std::size_t>(std::lround(depth / s.slab_thickness_m));
  s.von_karman = kappa;
  FluidColumn f(s);
  const double dt = 0.02;
  for (int n = 0; n < 20000; ++n) f.advance(dt, forcing.mean_acceleration_m_per_s2(n * dt, (n + 1) * dt), {});

  // Steady: the wall carries the whole column's driving force, τ_wall = ρ G H.
  const double g = forcing.acceleration_m_per_s2(0.0);
  const double u_star = std::sqrt(f.wall_stress_Pa() / s.density_kg_per_m3);
  EXPECT_NEAR(u_star / std::sqrt(g * depth), 1.0, 1e-4);

  // Least-squares slope of u against ln z over 100 ≤ z⁺ ≤ 1000 (1 to 10 mm: z/H ≤ 0.05, far from the top, where
  // the stress has fallen as (1 − z/H) and the slope with it as sqrt(1 − z/H), ≈ 1.5 % here).
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, m = 0.0;
  for (std::size_t k = 0; k < f.slabs(); ++k) {
    const double z = f.slab_centre_m(k);
    if (z < 1e-3 || z > 10e-3) continue;
    const double x = std::log(z), y = f.velocity()[k];
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    m += 1.0;
  }
  const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
  std::printf("log law: u* = %.5f m/s (sqrt(G H) = %.5f), du/dln z = %.5f m/s, (du/dln z) / (u*/kappa) = %.4f\n",
              u_star, std::sqrt(g * depth), slope, slope / (u_star / kappa));
  EXPECT_NEAR(slope / (u_star / kappa), 1.0, 0.05);
}

}  // namespace
}  // namespace sheetflow
