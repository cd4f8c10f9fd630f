// The one-dimensional wave-bottom boundary layer (SPEC §4): a stack of horizontal slabs over a no-slip base,
// each with one horizontal velocity, mixing-length eddy viscosity, implicit diffusion. Knows nothing of grains:
// it takes per-slab solid concentration and momentum sources and advances its velocities.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace sheetflow {

enum class FluidTop { stress_free, free_stream };  // zero stress through the top face, or u = U∞ on it

struct FluidColumnSettings {
  std::size_t slabs = 40;
  double slab_thickness_m = 1e-3;
  double density_kg_per_m3 = 1000.0;
  double kinematic_viscosity_m2_per_s = 1.0e-6;
  bool mixing_length = true;          // Prandtl mixing length, Li & Sawamoto (1995); false: laminar (ν_t = 0)
  double von_karman = 0.41;           // κ
  double packed_concentration = 0.6;  // c_max of the mixing length
  FluidTop top = FluidTop::stress_free;
};

class FluidColumn {
 public:
  explicit FluidColumn(const FluidColumnSettings& s);  // at rest, no solids; throws std::invalid_argument

  const FluidColumnSettings& settings() const { return s_; }
  std::size_t slabs() const { return u_.size(); }
  double dz() const { return s_.slab_thickness_m; }
  double height_m() const { return dz() * static_cast<double>(slabs()); }
  double slab_centre_m(std::size_t k) const { return (static_cast<double>(k) + 0.5) * dz(); }

  // Slab velocities u_k (m/s) at the slab centres, k = 0 at the base.
  std::span<const double> velocity() const { return u_; }
  std::span<double> velocity() { return u_; }
  // Solid concentration c_k of each slab (set by the coupling before each step; 0 without grains). The
  // fluid fraction is ε_k = 1 − c_k.
  std::span<const double> concentration() const { return c_; }
  std::span<double> concentration() { return c_; }

  // One step of dt (s), SPEC §4: ρ ε_k Δz ∂u_k/∂t = ε_k Δz ρ G + τ_{k+½} − τ_{k−½} + S_k, implicit in the
  // diffusion (Thomas algorithm), ν_t from the velocities at the start of the step. G = dU∞/dt = −(1/ρ)∂p/∂x
  // (m/s²); S_k (N/m², one per slab or empty for none) the momentum source per unit plan area from the
  // grains (minus their drag and added-mass forces over A); u_top (m/s) the top-face velocity when
  // top == free_stream (ignored otherwise).
  void advance(double dt, double pressure_gradient_m_per_s2, std::span<const double> source_N_per_m2,
               double u_top_m_per_s = 0.0);

  // The grains' share of the slab balance that the coupling treats implicitly (per unit plan area, one per
  // slab): an added inertia a_k (kg/m²) on ∂u_k/∂t and a drag b_k u_k' (kg/(m² s)) at the new velocity, so
  // (ρ ε_k Δz + a_k)(u_k' − u_k)/dt = ε_k Δz ρ G + τ'_{k+½} − τ'_{k−½} + S_k − b_k u_k'.
  void advance(double dt, double pressure_gradient_m_per_s2, std::span<const double> source_N_per_m2,
               double u_top_m_per_s, std::span<const double> added_inertia_kg_per_m2,
               std::span<const double> drag_kg_per_m2_s);

  // The same with grain terms that couple neighbouring slabs (a grain feeling a velocity interpolated between
  // two slab centres): symmetric tridiagonal a and b given by their diagonals and their upper diagonals
  // (entry (k, k+1), n − 1 of them, or empty for none), so that
  // ρ ε_k Δz (u_k' − u_k)/dt + Σ_l a_kl (u_l' − u_l)/dt = ε_k Δz ρ G + τ'_{k+½} − τ'_{k−½} + S_k − Σ_l b_kl u_l'.
  void advance(double dt, double pressure_gradient_m_per_s2, std::span<const double> source_N_per_m2,
               double u_top_m_per_s, std::span<const double> added_inertia_kg_per_m2,
               std::span<const double> drag_kg_per_m2_s, std::span<const double> added_inertia_upper_kg_per_m2,
               std::span<const double> drag_upper_kg_per_m2_s);

  // Face quantities, face j at z = j Δz, j = 0 (the wall) … slabs() (the top), from the current state.
  std::vector<double> mixing_length_m() const;  // l_j, 0 on the wall face; all 0 if mixing_length off
  // ν_t,j = l_j² |∂u/∂z|_j: 0 on the wall (l_0 = 0) and on a stress-free top; on a free-stream top
  // ∂u/∂z = (u_top − u of the top slab)/(Δz/2) with the last step's u_top, so the Dirichlet face carries the
  // eddy viscosity as the faces below it do.
  std::vector<double> eddy_viscosity_m2_per_s() const;
  // τ_j = ρ ε_j (ν + ν_t,j) ∂u/∂z|_j, ε_j the mean of the two slabs' ε (the one slab's on the wall and top).
  std::vector<double> shear_stress_Pa() const;
  double wall_stress_Pa() const;  // τ_0 = ρ ε_1 ν u_1 / (Δz/2), ε_1 and u_1 those of the bottom slab (k = 0)
  // The top-face velocity u_top given to the last step (0 at rest; meaningful only for a free-stream top).
  double top_velocity_m_per_s() const { return u_top_; }
  // Σ ρ ε_k Δz u_k (kg/(m s)): fluid momentum per unit plan area.
  double momentum_per_area() const;

 private:
  // Face j's ∂u/∂z (1/s) and fluid fraction ε_j from the current state; ν_t on the faces into `nu_t`
  // (length slabs() + 1, no allocation).
  friend struct CheckpointAccess;  // io/checkpoint.cpp: exact save and restore
  double face_gradient_per_s(std::size_t j) const;
  double face_fluid_fraction(std::size_t j) const;
  void eddy_viscosity_into(std::span<double> nu_t) const;

  FluidColumnSettings s_;
  std::vector<double> u_, c_;
  double u_top_ = 0.0;
  std::vector<double> sub_, diag_, super_, rhs_, work_;  // the tridiagonal system, reused every step
  std::vector<double> faces_;                            // ν_t, then the conductances, on the faces; reused
};

}  // namespace sheetflow
