// The slab momentum balance of SPEC §4, advanced by backward Euler in the diffusion with ν_t lagged.
#include "sheetflow/fluid/fluid_column.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sheetflow/fluid/mixing_length.hpp"
#include "sheetflow/fluid/tridiagonal.hpp"

namespace sheetflow {

namespace {

void require_positive(double value, const char* name, const char* what) {
  if (!(std::isfinite(value) && value > 0.0)) {
    std::ostringstream m;
    m << "fluid column: " << name << " = " << value << " is not a positive finite number; give " << what;
    throw std::invalid_argument(m.str());
  }
}

void require_finite(double value, const std::string& name) {
  if (!std::isfinite(value)) {
    std::ostringstream m;
    m << "fluid column: " << name << " = " << value << " is not a finite number";
    throw std::invalid_argument(m.str());
  }
}

}  // namespace

FluidColumn::FluidColumn(const FluidColumnSettings& s) : s_(s) {
  if (s_.slabs == 0) throw std::invalid_argument("fluid column: slabs = 0; give at least one slab");
  require_positive(s_.slab_thickness_m, "slab_thickness_m", "the slab thickness in metres (1e-3 in the paper)");
  require_positive(s_.density_kg_per_m3, "density_kg_per_m3", "the fluid density in kg/m^3 (1000 for water)");
  require_positive(s_.kinematic_viscosity_m2_per_s, "kinematic_viscosity_m2_per_s",
                   "the kinematic viscosity in m^2/s (1e-6 for water)");
  require_positive(s_.von_karman, "von_karman", "the von Karman constant (0.41)");
  if (!(s_.packed_concentration > 0.0 && s_.packed_concentration < 1.0)) {
    std::ostringstream m;
    m << "fluid column: packed_concentration = " << s_.packed_concentration
      << " is not in (0, 1); give the packed-bed solid concentration c_max of the mixing length (about 0.6)";
    throw std::invalid_argument(m.str());
  }
  const std::size_t n = s_.slabs;
  u_.assign(n, 0.0);
  c_.assign(n, 0.0);
  for (auto* v : {&sub_, &diag_, &super_, &rhs_, &work_}) v->assign(n, 0.0);
  faces_.assign(n + 1, 0.0);
}

// Face j: the wall (j = 0) is at half a slab below the centre of slab 0 and has u = 0; the top face
// (j = N) is half a slab above the top centre and has u = u_top on a free-stream top; face 0 < j < N joins
// the centres of slabs j − 1 and j, one slab apart.
double FluidColumn::face_gradient_per_s(std::size_t j) const {
  const std::size_t n = slabs();
  if (j == 0) return u_[0] / (0.5 * dz());
  if (j == n) return s_.top == FluidTop::free_stream ? (u_top_ - u_[n - 1]) / (0.5 * dz()) : 0.0;
  return (u_[j] - u_[j - 1]) / dz();
}

// ε on a face between two slabs is the mean of the two slabs' ε (SPEC §4 leaves it open); the wall and top
// faces take the ε of their one slab.
double FluidColumn::face_fluid_fraction(std::size_t j) const {
  const std::size_t n = slabs();
  if (j == 0) return 1.0 - c_[0];
  if (j == n) return 1.0 - c_[n - 1];
  return 1.0 - 0.5 * (c_[j - 1] + c_[j]);
}

void FluidColumn::eddy_viscosity_into(std::span<double> nu_t) const {
  if (!s_.mixing_length) {
    std::fill(nu_t.begin(), nu_t.end(), 0.0);
    return;
  }
  li_sawamoto_mixing_length(c_, dz(), s_.von_karman, s_.packed_concentration, nu_t);
  // ν_t = l² |∂u/∂z| (SPEC §4); the wall face has l = 0, and a stress-free top has ∂u/∂z = 0.
  for (std::size_t j = 0; j < nu_t.size(); ++j) nu_t[j] *= nu_t[j] * std::abs(face_gradient_per_s(j));
}

void FluidColumn::advance(double dt, double g, std::span<const double> source, double u_top) {
  advance(dt, g, source, u_top, {}, {});
}

void FluidColumn::advance(double dt, double g, std::span<const double> source, double u_top,
                          std::span<const double> inertia, std::span<const double> drag) {
  advance(dt, g, source, u_top, inertia, drag, {}, {});
}

void FluidColumn::advance(double dt, double g, std::span<const double> source, double u_top,
                          std::span<const double> inertia, std::span<const double> drag,
                          std::span<const double> inertia_up, std::span<const double> drag_up) {
  const std::size_t n = slabs();
  for (const auto* extra : {&inertia, &drag}) {
    if (!extra->empty() && extra->size() != n)
      throw std::invalid_argument("fluid column: " + std::to_string(extra->size()) + " grain terms for " +
                                  std::to_string(n) + " slabs; give one per slab or none");
  }
  for (const auto* extra : {&inertia_up, &drag_up}) {
    if (!extra->empty() && extra->size() + 1 != n)
      throw std::invalid_argument("fluid column: " + std::to_string(extra->size()) +
                                  " grain terms between neighbouring slabs for " + std::to_string(n) +
                                  " slabs; give one per pair of neighbours or none");
  }
  require_positive(dt, "time step dt", "the fluid step in seconds");
  require_finite(g, "pressure gradient G");
  if (!source.empty() && source.size() != n) {
    throw std::invalid_argument("fluid column: " + std::to_string(source.size()) + " momentum sources for " +
                                std::to_string(n) + " slabs; give one per slab or none");
  }
  for (std::size_t k = 0; k < source.size(); ++k) require_finite(source[k], "source of slab " + std::to_string(k));
  if (s_.top == FluidTop::free_stream) require_finite(u_top, "top velocity u_top");
  for (std::size_t k = 0; k < n; ++k) {
    if (!(c_[k] >= 0.0 && c_[k] < 1.0)) {
      std::ostringstream m;
      m << "fluid column: slab " << k << " has solid concentration " << c_[k]
        << ", outside [0, 1): its fluid fraction 1 - c must be positive; cap the concentration below 1";
      throw std::invalid_argument(m.str());
    }
  }

  // Face conductances D_j = ρ ε_j (ν + ν_t,j) / (distance between the points face j joins), with ν_t from
  // the velocities at the start of the step, so that τ_j = D_j (u above − u below).
  const double rho = s_.density_kg_per_m3, nu = s_.kinematic_viscosity_m2_per_s;
  auto& d = faces_;
  eddy_viscosity_into(d);
  for (std::size_t j = 0; j <= n; ++j) {
    const double distance = (j == 0 || j == n) ? 0.5 * dz() : dz();
    d[j] = rho * face_fluid_fraction(j) * (nu + d[j]) / distance;
  }
  if (s_.top == FluidTop::stress_free) d[n] = 0.0;

  // Backward Euler, SPEC §4, with M_k = ρ ε_k Δz:
  // M_k (u_k' − u_k) = dt [ε_k Δz ρ G + S_k + D_{k+1} (u_{k+1}' − u_k') − D_k (u_k' − u_{k−1}')],
  // u_{−1}' = 0 (no slip), u_N' = u_top on a free-stream top (D_N = 0 on a stress-free one).
  for (std::size_t k = 0; k < n; ++k) {
    const double m = rho * (1.0 - c_[k]) * dz();
    const double a = inertia.empty() ? 0.0 : inertia[k], b = drag.empty() ? 0.0 : drag[k];
    sub_[k] = -dt * d[k];
    super_[k] = -dt * d[k + 1];
    diag_[k] = m + a + dt * (d[k] + d[k + 1] + b);
    rhs_[k] = (m + a) * u_[k] + dt * (m * g + (source.empty() ? 0.0 : source[k]));
  }
  // Grain terms between slabs k and k+1 (symmetric): a_k,k+1 (u' − u) of the neighbour on the left, b u' too.
  if (!inertia_up.empty() || !drag_up.empty()) {
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double a = inertia_up.empty() ? 0.0 : inertia_up[k], b = drag_up.empty() ? 0.0 : drag_up[k];
      super_[k] += a + dt * b;
      sub_[k + 1] += a + dt * b;
      rhs_[k] += a * u_[k + 1];
      rhs_[k + 1] += a * u_[k];
    }
  }
  if (s_.top == FluidTop::free_stream) rhs_[n - 1] += dt * d[n] * u_top;
  solve_tridiagonal(sub_, diag_, super_, rhs_, u_, work_);
  u_top_ = u_top;
}

std::vector<double> FluidColumn::mixing_length_m() const {
  std::vector<double> l(slabs() + 1, 0.0);
  if (s_.mixing_length) li_sawamoto_mixing_length(c_, dz(), s_.von_karman, s_.packed_concentration, l);
  return l;
}

std::vector<double> FluidColumn::eddy_viscosity_m2_per_s() const {
  std::vector<double> nu_t(slabs() + 1);
  eddy_viscosity_into(nu_t);
  return nu_t;
}

std::vector<double> FluidColumn::shear_stress_Pa() const {
  std::vector<double> tau = eddy_viscosity_m2_per_s();
  const double rho = s_.density_kg_per_m3, nu = s_.kinematic_viscosity_m2_per_s;
  for (std::size_t j = 0; j < tau.size(); ++j) {
    tau[j] = rho * face_fluid_fraction(j) * (nu + tau[j]) * face_gradient_per_s(j);
  }
  return tau;
}

double FluidColumn::wall_stress_Pa() const {
  return s_.density_kg_per_m3 * face_fluid_fraction(0) * s_.kinematic_viscosity_m2_per_s * face_gradient_per_s(0);
}

double FluidColumn::momentum_per_area() const {
  double sum = 0.0;
  for (std::size_t k = 0; k < slabs(); ++k) sum += (1.0 - c_[k]) * u_[k];
  return s_.density_kg_per_m3 * dz() * sum;
}

}  // namespace sheetflow
