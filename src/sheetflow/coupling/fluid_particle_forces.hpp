// The only place that knows both fluid and grains (SPEC §5, paper eq. 2.9): buoyancy, pressure gradient,
// added mass and drag on every grain, and the same drag and added-mass forces back on the fluid slabs.
#pragma once

#include <vector>

#include "sheetflow/coupling/slab_concentration.hpp"
#include "sheetflow/fluid/fluid_column.hpp"
#include "sheetflow/fluid/free_stream.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

struct CouplingSettings {
  double added_mass_coefficient = 0.5;  // c_m (Batchelor 1967)
  // Slab concentrations are capped here for the fluid fraction and c* (the CM rule can overfill a slab;
  // c* diverges at c ≈ 0.791).
  double concentration_cap = 0.74;
  ConcentrationRule rule = ConcentrationRule::centre_of_mass;
};

class FluidCoupling {
 public:
  FluidCoupling(FluidColumn column, FreeStream free_stream, const CouplingSettings& settings);

  // Gives every mobile body the translational inverse mass 1/((ρ_s + c_m ρ) V): eq. 2.9 with its du_s/dt
  // added-mass term moved to the left (SPEC §5). Idempotent (computed from the body mass and volume).
  void attach(World& w);

  // Forces for time t_s on every body, after contacts and gravity are in (the added-mass reaction needs
  // each body's acceleration): buoyancy −ρ V g (g the world gravity, tilted for a bed slope), pressure
  // gradient ρ V G x̂, added mass ρ V c_m ∂u_k/∂t x̂ (∂u_k/∂t of the last fluid step), drag β (u − u_s)
  // with u = u_k x̂ of the body's CM slab. Fixed bodies take no force but drag the fluid as obstacles.
  // Records the slab sources S_k = −(1/A) Σ (drag_x + ρ V c_m (∂u_k/∂t − a_x)) for advance().
  // G is the mean of dU∞/dt over the step (t_s − dt_s, t_s] (the instantaneous value when dt_s = 0, a force
  // evaluation without a step), so that the frictionless fluid follows U∞ exactly.
  void add_forces(World& w, double t_s, double dt_s);

  // Advances the fluid by dt to time t_s with the sources and G of the last add_forces.
  void advance(double dt_s, double t_s);

  const FluidColumn& column() const { return column_; }
  const FreeStream& free_stream() const { return free_stream_; }
  const CouplingSettings& settings() const { return s_; }
  // Uncapped slab concentrations of the last add_forces.
  const std::vector<double>& raw_concentration() const { return raw_c_; }
  // x force of the fluid on the fixed bodies in the last add_forces (N): momentum leaving through the bed.
  double force_on_fixed_bodies_N() const { return fixed_force_x_; }

 private:
  FluidColumn column_;
  FreeStream free_stream_;
  CouplingSettings s_;
  std::vector<double> raw_c_, source_, dudt_, previous_u_;
  std::vector<double> d_n_;  // volume-equivalent diameter of each body, m
  double fixed_force_x_ = 0.0;
  double pressure_gradient_ = 0.0;  // G of the last add_forces, m/s^2
};

}  // namespace sheetflow
