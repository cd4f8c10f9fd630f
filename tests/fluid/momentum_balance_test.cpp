// Shows that a fluid step conserves momentum (SPEC §4): over one step the column gains exactly the impulse of the
// pressure gradient, the sources, the wall stress and, on a free-stream top, the top-face stress; and that
// every slab obeys its own backward-Euler balance with the face stresses of SPEC §4.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "sheetflow/fluid/fluid_column.hpp"

namespace sheetflow {
namespace {

// A column with a packed bed in its lower slabs, a suspension above and random velocities: nothing symmetric
// that could hide a wrong sign or index.
FluidColumn random_column(FluidTop top, bool mixing_length, std::mt19937& rng) {
  FluidColumnSettings s;
  s.slabs = 30;
  s.slab_thickness_m = 0.7e-3;
  s.mixing_length = mixing_length;
  s.top = top;
  FluidColumn column(s);
  std::uniform_real_distribution<double> speed(-0.5, 1.0), dilute(0.0, 0.4);
  auto c = column.concentration();
  auto u = column.velocity();
  for (std::size_t k = 0; k < column.slabs(); ++k) {
    c[k] = k < 6 ? 0.62 : k < 12 ? dilute(rng) : 0.0;
    u[k] = speed(rng);
  }
  return column;
}

std::vector<double> random_sources(std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<double> s(-20.0, 20.0);
  std::vector<double> v(n);
  for (double& x : v) x = s(rng);
  return v;
}

double sum(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  return s;
}

// ρ G Σ ε_k Δz: the pressure gradient's force on the fluid per unit plan area.
double pressure_force(const FluidColumn& f, double g) {
  double fluid_height = 0.0;
  for (const double c : f.concentration()) fluid_height += (1.0 - c) * f.dz();
  return f.settings().density_kg_per_m3 * g * fluid_height;
}

TEST(FluidMomentum, StressFreeColumnGainsThePressureSourceAndWallImpulseExactly) {
  std::mt19937 rng(2024);
  FluidColumn f = random_column(FluidTop::stress_free, true, rng);
  for (int step = 0; step < 20; ++step) {
    const double dt = 1e-3 * (1.0 + step % 3), g = 2.0 * std::cos(0.3 * step);
    const std::vector<double> s = random_sources(f.slabs(), rng);
    const double before = f.momentum_per_area();
    f.advance(dt, g, s);
    const double gain = f.momentum_per_area() - before;
    const double impulse = dt * (pressure_force(f, g) + sum(s) - f.wall_stress_Pa());
    EXPECT_NEAR(gain, impulse, 1e-13 * (std::abs(before) + dt * 20.0 * 30.0)) << "step " << step;
  }
}

TEST(FluidMomentum, FreeStreamColumnAlsoGainsTheTopFaceImpulse) {
  std::mt19937 rng(77);
  FluidColumn f = random_column(FluidTop::free_stream, true, rng);
  const double rho = f.settings().density_kg_per_m3, nu = f.settings().kinematic_viscosity_m2_per_s;
  const std::size_t top = f.slabs() - 1;
  for (int step = 0; step < 20; ++step) {
    const double dt = 2e-3, g = -1.0 + 0.1 * step, u_top = 1.2 * std::sin(0.5 * step);
    const std::vector<double> s = random_sources(f.slabs(), rng);
    // The step's top-face ν_t is lagged: from the state (and the last u_top) at the start of the step.
    const double nu_t_top = f.eddy_viscosity_m2_per_s().back();
    const double before = f.momentum_per_area();
    f.advance(dt, g, s, u_top);
    const double top_stress =
        rho * (1.0 - f.concentration()[top]) * (nu + nu_t_top) * (u_top - f.velocity()[top]) / (0.5 * f.dz());
    const double gain = f.momentum_per_area() - before;
    const double impulse = dt * (pressure_force(f, g) + sum(s) - f.wall_stress_Pa() + top_stress);
    EXPECT_NEAR(gain, impulse, 1e-13 * (std::abs(before) + dt * 20.0 * 30.0)) << "step " << step;
    if (step > 0) {
      EXPECT_GT(nu_t_top, 0.0) << "the Dirichlet top face carries eddy viscosity";
    }
  }
}

TEST(FluidMomentum, EverySlabObeysItsBackwardEulerBalanceWithLaggedEddyViscosity) {
  // SPEC §4, written out here independently of the column's code:
  // ρ ε_k Δz (u_k^{n+1} − u_k^n)/dt = ε_k Δz ρ G + τ_{k+½} − τ_{k−½} + S_k, τ_j = ρ ε_j (ν + ν_t,j^n) ∂u/∂z|_j^{n+1},
  // ε_j the mean of the two slabs' ε, ν_t^n = l² |∂u/∂z|^n from the start of the step, l = κ ∫ (c_max − c)/c_max,
  // ∂u/∂z over Δz between centres and over Δz/2 to the wall (u = 0) and to a free-stream top (u = u_top); the
  // wall stress has ν only (l = 0 there).
  std::mt19937 rng(5);
  for (const FluidTop top : {FluidTop::stress_free, FluidTop::free_stream}) {
    FluidColumn f = random_column(top, true, rng);
    const std::size_t n = f.slabs();
    const double dt = 5e-3, g = 0.8, u_top_before = 0.3, u_top = 0.9, dz = f.dz();
    const double rho = f.settings().density_kg_per_m3, nu = f.settings().kinematic_viscosity_m2_per_s;
    f.advance(dt, g, {}, u_top_before);  // so that the top face's lagged gradient uses u_top_before
    const std::vector<double> u0(f.velocity().begin(), f.velocity().end());
    const std::vector<double> c(f.concentration().begin(), f.concentration().end());
    // Mixing length: slabs 0–5 are packed (c = 0.62 ≥ c_max = 0.6), so l = 0 up to face 6.
    std::vector<double> l(n + 1, 0.0);
    for (std::size_t j = 7; j <= n; ++j) l[j] = l[j - 1] + 0.41 * dz * (0.6 - c[j - 1]) / 0.6;
    auto gradient = [&](const std::vector<double>& u, double ut, std::size_t j) {
      if (j == 0) return u[0] / (0.5 * dz);
      if (j == n) return top == FluidTop::free_stream ? (ut - u[n - 1]) / (0.5 * dz) : 0.0;
      return (u[j] - u[j - 1]) / dz;
    };
    const std::vector<double> s = random_sources(n, rng);
    f.advance(dt, g, s, u_top);
    const std::vector<double> u1(f.velocity().begin(), f.velocity().end());
    std::vector<double> tau(n + 1);
    for (std::size_t j = 0; j <= n; ++j) {
      const double eps = j == 0 ? 1.0 - c[0] : j == n ? 1.0 - c[n - 1] : 1.0 - 0.5 * (c[j - 1] + c[j]);
      const double nu_t = l[j] * l[j] * std::abs(gradient(u0, u_top_before, j));
      tau[j] = rho * eps * (nu + nu_t) * gradient(u1, u_top, j);
    }
    EXPECT_DOUBLE_EQ(tau[0], f.wall_stress_Pa());
    for (std::size_t k = 0; k < n; ++k) {
      const double eps = 1.0 - c[k];
      const double lhs = rho * eps * dz * (u1[k] - u0[k]) / dt;
      const double rhs = eps * dz * rho * g + tau[k + 1] - tau[k] + s[k];
      const double scale = std::abs(lhs) + std::abs(tau[k + 1]) + std::abs(tau[k]) + std::abs(s[k]);
      EXPECT_NEAR(lhs, rhs, 1e-10 * scale) << "slab " << k << (top == FluidTop::free_stream ? ", free-stream top" : "");
    }
  }
}

TEST(FluidMomentum, GrainTermsCouplingNeighbouringSlabsEnterEachSlabsBalanceAsStated) {
  // Grains between two slab centres (weights 1 − w and w) add symmetric tridiagonal inertia a_kl and drag b_kl:
  // ρ ε_k Δz (u_k' − u_k)/dt + Σ_l a_kl (u_l' − u_l)/dt = ε_k Δz ρ G + τ'_{k+½} − τ'_{k−½} + S_k − Σ_l b_kl u_l'.
  // Laminar, so that τ' = ρ ε ν ∂u'/∂z is what the column reports after the step.
  std::mt19937 rng(31);
  FluidColumn f = random_column(FluidTop::stress_free, false, rng);
  const std::size_t n = f.slabs();
  std::vector<double> a(n, 0.0), b(n, 0.0), a_up(n - 1, 0.0), b_up(n - 1, 0.0);
  std::uniform_real_distribution<double> u01;
  for (int grain = 0; grain < 80; ++grain) {
    const auto l = static_cast<std::size_t>(u01(rng) * static_cast<double>(n - 1));
    const double w = u01(rng), ag = 0.5 * u01(rng), bg = 40.0 * u01(rng);
    a[l] += (1 - w) * (1 - w) * ag, a[l + 1] += w * w * ag, a_up[l] += (1 - w) * w * ag;
    b[l] += (1 - w) * (1 - w) * bg, b[l + 1] += w * w * bg, b_up[l] += (1 - w) * w * bg;
  }
  const double dt = 2e-3, g = -0.7, dz = f.dz(), rho = f.settings().density_kg_per_m3;
  const std::vector<double> s = random_sources(n, rng);
  const std::vector<double> u0(f.velocity().begin(), f.velocity().end());
  f.advance(dt, g, s, 0.0, a, b, a_up, b_up);
  const std::vector<double> u1(f.velocity().begin(), f.velocity().end());
  const std::vector<double> tau = f.shear_stress_Pa();
  const auto at = [&](const std::vector<double>& diag, const std::vector<double>& up, const std::vector<double>& u,
                      std::size_t k) {
    double sum = diag[k] * u[k];
    if (k > 0) sum += up[k - 1] * u[k - 1];
    if (k + 1 < n) sum += up[k] * u[k + 1];
    return sum;
  };
  double largest_coupling = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double eps = 1.0 - f.concentration()[k];
    const double lhs = rho * eps * dz * (u1[k] - u0[k]) / dt + (at(a, a_up, u1, k) - at(a, a_up, u0, k)) / dt;
    const double rhs = eps * dz * rho * g + tau[k + 1] - tau[k] + s[k] - at(b, b_up, u1, k);
    const double scale = std::abs(lhs) + std::abs(tau[k + 1]) + std::abs(tau[k]) + std::abs(s[k]) +
                         std::abs(at(b, b_up, u1, k));
    EXPECT_NEAR(lhs, rhs, 1e-10 * scale) << "slab " << k;
    if (k + 1 < n) largest_coupling = std::max(largest_coupling, std::abs(b_up[k] * u1[k + 1]));
  }
  EXPECT_GT(largest_coupling, 1.0) << "the neighbour terms were large enough to matter";
}

TEST(FluidMomentum, ReportedFaceStressesAreThoseOfTheCurrentState) {
  std::mt19937 rng(11);
  for (const FluidTop top : {FluidTop::stress_free, FluidTop::free_stream}) {
    FluidColumn f = random_column(top, true, rng);
    f.advance(1e-3, 0.5, {}, 0.7);
    const std::size_t n = f.slabs();
    const double rho = f.settings().density_kg_per_m3, nu = f.settings().kinematic_viscosity_m2_per_s;
    const std::vector<double> l = f.mixing_length_m(), nu_t = f.eddy_viscosity_m2_per_s(), tau = f.shear_stress_Pa();
    const auto u = f.velocity();
    const auto c = f.concentration();
    EXPECT_EQ(l[0], 0.0);
    EXPECT_EQ(nu_t[0], 0.0);
    EXPECT_DOUBLE_EQ(tau[0], rho * (1.0 - c[0]) * nu * u[0] / (0.5 * f.dz()));
    for (std::size_t j = 1; j < n; ++j) {
      const double du_dz = (u[j] - u[j - 1]) / f.dz();
      EXPECT_DOUBLE_EQ(nu_t[j], l[j] * l[j] * std::abs(du_dz)) << "face " << j;
      EXPECT_DOUBLE_EQ(tau[j], rho * (1.0 - 0.5 * (c[j - 1] + c[j])) * (nu + nu_t[j]) * du_dz) << "face " << j;
    }
    if (top == FluidTop::stress_free) {
      EXPECT_EQ(nu_t[n], 0.0);
      EXPECT_EQ(tau[n], 0.0);
    } else {
      EXPECT_EQ(f.top_velocity_m_per_s(), 0.7);
      const double du_dz = (0.7 - u[n - 1]) / (0.5 * f.dz());
      EXPECT_DOUBLE_EQ(nu_t[n], l[n] * l[n] * std::abs(du_dz));
      EXPECT_DOUBLE_EQ(tau[n], rho * (1.0 - c[n - 1]) * (nu + nu_t[n]) * du_dz);
    }
  }
}

}  // namespace
}  // namespace sheetflow
