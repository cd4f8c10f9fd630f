// The fluid-grain exchange with the fluid velocity interpolated at each grain's centre (an option beside the
// paper's CM-slab rule; docs/MODEL.md "a settled bed can lock"). A grain whose CM is at height z between the
// centres z_l < z ≤ z_l + Δz of slabs l and l + 1 feels u_g = (1 − w) u_l + w u_{l+1}, w = (z − z_l)/Δz (the
// one slab's u below the first centre and above the last), and its reaction on the fluid, the same eq. 2.9
// terms as with the CM rule, is shared between the two slabs with the same weights. Its implicit drag and
// added mass then couple the two slabs (terms w_k w_l): a symmetric tridiagonal block the column solves with
// its diffusion. The weights sum to one, so what the grains gain the fluid loses, exactly as before.
#include <cmath>

#include "sheetflow/coupling/fluid_particle_forces.hpp"

namespace sheetflow {

namespace {

// Lower slab and the weight of the one above it for a grain centre at z (m); returns the CM slab.
std::size_t bracketing_slabs(double z, double dz, std::size_t n, std::size_t& lower, double& upper_weight) {
  const std::size_t k = slab_of(z, dz, n);
  const double centre = (static_cast<double>(k) + 0.5) * dz;
  if (z >= centre) {
    lower = k;
    upper_weight = k + 1 < n ? (z - centre) / dz : 0.0;
  } else if (k > 0) {
    lower = k - 1;
    upper_weight = 1.0 - (centre - z) / dz;
  } else {
    lower = 0;
    upper_weight = 0.0;
  }
  return k;
}

}  // namespace

void FluidCoupling::first_pass_interpolated(World& w, std::size_t i0, std::size_t i1, double* source,
                                            double* inertia, double* drag, double* inertia_up, double* drag_up) {
  Bodies& b = w.bodies;
  const std::size_t n = column_.slabs();
  const double dz = column_.dz(), top = column_.height_m();
  const double rho = column_.settings().density_kg_per_m3, cm = s_.added_mass_coefficient;
  const double inv_area = 1.0 / w.box.plan_area();
  const auto u = column_.velocity();
  for (std::size_t i = i0; i < i1; ++i) {
    std::size_t l = 0;
    double wu = 0.0;
    const std::size_t k = bracketing_slabs(b.position[i].z, dz, n, l, wu);  // c* is that of the CM slab k
    const double wl = 1.0 - wu;
    slab_[i] = l;
    upper_weight_[i] = wu;
    const double u_g = wu > 0.0 ? wl * u[l] + wu * u[l + 1] : u[l];
    const bool above = b.position[i].z >= top;  // as with the CM rule: dilute, and nothing to the column
    const Vec3 slip = Vec3{u_g, 0.0, 0.0} - b.velocity[i];
    const double beta = drag_of_[i].factor(norm(slip), above ? 1.0 : correction_[k]);
    const double alpha = rho * b.volume[i] * cm;
    beta_[i] = beta;
    const bool frozen = b.frozen(i);
    if (!frozen) b.force[i] += Vec3{rho * b.volume[i] * pressure_gradient_, 0.0, 0.0} - w.gravity * (rho * b.volume[i]);
    if (above && !frozen) continue;
    const double phi = frozen ? 1.0 : b.mass[i] * b.inv_mass[i];
    const double a = phi * alpha * inv_area, d = phi * beta * inv_area;
    const double s = frozen ? 0.0 : (phi * beta * b.velocity[i].x + alpha * b.inv_mass[i] * b.force[i].x) * inv_area;
    inertia[l] += wl * wl * a;
    drag[l] += wl * wl * d;
    source[l] += wl * s;
    if (wu > 0.0) {
      inertia[l + 1] += wu * wu * a;
      drag[l + 1] += wu * wu * d;
      source[l + 1] += wu * s;
      inertia_up[l] += wl * wu * a;
      drag_up[l] += wl * wu * d;
    }
  }
}

void FluidCoupling::second_pass_interpolated(World& w, std::size_t i0, std::size_t i1, double& fixed_x,
                                             std::size_t& bad) const {
  Bodies& b = w.bodies;
  const double rho = column_.settings().density_kg_per_m3, cm = s_.added_mass_coefficient;
  const auto u = column_.velocity();
  for (std::size_t i = i0; i < i1; ++i) {
    const std::size_t l = slab_[i];
    const double wu = upper_weight_[i], wl = 1.0 - wu;
    const double u_g = wu > 0.0 ? wl * u[l] + wu * u[l + 1] : u[l];
    const double dudt_g = wu > 0.0 ? wl * dudt_[l] + wu * dudt_[l + 1] : dudt_[l];
    const double alpha = rho * b.volume[i] * cm;
    const Vec3 slip = Vec3{u_g, 0.0, 0.0} - b.velocity[i];
    if (b.frozen(i)) {
      fixed_x += beta_[i] * slip.x + alpha * dudt_g;
      continue;
    }
    b.force[i] += slip * beta_[i] + Vec3{alpha * dudt_g, 0.0, 0.0};
    if (!std::isfinite(b.force[i].x) && bad == b.size()) bad = i;
  }
}

}  // namespace sheetflow
