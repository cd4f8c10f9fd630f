// Fluid-grain momentum exchange, paper eq. 2.9 (SPEC §5).
#include "sheetflow/coupling/fluid_particle_forces.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sheetflow/coupling/drag_law.hpp"

namespace sheetflow {

FluidCoupling::FluidCoupling(FluidColumn column, FreeStream free_stream, const CouplingSettings& s)
    : column_(std::move(column)), free_stream_(std::move(free_stream)), s_(s) {
  if (!(s_.added_mass_coefficient >= 0.0))
    throw std::invalid_argument("added_mass_coefficient must be >= 0 (0.5 for spheres)");
  if (!(s_.concentration_cap > 0.0 && s_.concentration_cap < 0.79))
    throw std::invalid_argument("concentration_cap must be in (0, 0.79): c* = (1 - c - c^2/3)^(-5/2) diverges at 0.791");
  const std::size_t n = column_.slabs();
  raw_c_.assign(n, 0.0);
  source_.assign(n, 0.0);
  dudt_.assign(n, 0.0);
  previous_u_.assign(n, 0.0);
}

void FluidCoupling::attach(World& w) {
  const double rho = column_.settings().density_kg_per_m3;
  Bodies& b = w.bodies;
  d_n_.resize(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    d_n_[i] = std::cbrt(6.0 * b.volume[i] / std::numbers::pi);
    if (!b.frozen(i)) b.inv_mass[i] = 1.0 / (b.mass[i] + s_.added_mass_coefficient * rho * b.volume[i]);
  }
}

void FluidCoupling::add_forces(World& w, double t, double dt) {
  Bodies& b = w.bodies;
  if (d_n_.size() != b.size()) throw std::logic_error("FluidCoupling::add_forces before attach");
  const std::size_t n = column_.slabs();
  const double dz = column_.dz();
  slab_concentration(w, dz, s_.rule, raw_c_);
  auto c = column_.concentration();
  for (std::size_t k = 0; k < n; ++k) c[k] = std::min(raw_c_[k], s_.concentration_cap);

  const double rho = column_.settings().density_kg_per_m3;
  const double nu = column_.settings().kinematic_viscosity_m2_per_s;
  const double cm = s_.added_mass_coefficient;
  pressure_gradient_ = dt > 0.0 ? free_stream_.mean_acceleration_m_per_s2(t - dt, t) : free_stream_.acceleration_m_per_s2(t);
  const double g_fs = pressure_gradient_;
  const double inv_area = 1.0 / w.box.plan_area();
  const auto u = column_.velocity();
  std::fill(source_.begin(), source_.end(), 0.0);
  fixed_force_x_ = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const std::size_t k = slab_of(b.position[i].z, dz, n);
    const Vec3 slip = Vec3{u[k], 0.0, 0.0} - b.velocity[i];
    const Vec3 drag = slip * drag_factor(norm(slip), d_n_[i], c[k], rho, nu);
    const double v = b.volume[i];
    if (b.frozen(i)) {
      // An obstacle: it takes the fluid's drag and the added mass of the fluid accelerating past it.
      const double f = drag.x + rho * v * cm * dudt_[k];
      fixed_force_x_ += f;
      source_[k] -= f * inv_area;
      continue;
    }
    b.force[i] += drag - w.gravity * (rho * v) + Vec3{rho * v * (g_fs + cm * dudt_[k]), 0.0, 0.0};
    // The body's acceleration with every force in; the added-mass force it felt is ρ V c_m (∂u/∂t − a_x).
    const double a_x = b.force[i].x * b.inv_mass[i];
    source_[k] -= (drag.x + rho * v * cm * (dudt_[k] - a_x)) * inv_area;
  }
}

void FluidCoupling::advance(double dt, double t) {
  const auto u = column_.velocity();
  std::copy(u.begin(), u.end(), previous_u_.begin());
  column_.advance(dt, pressure_gradient_, source_, free_stream_.velocity_m_per_s(t));
  for (std::size_t k = 0; k < u.size(); ++k) dudt_[k] = (u[k] - previous_u_[k]) / dt;
}

}  // namespace sheetflow
