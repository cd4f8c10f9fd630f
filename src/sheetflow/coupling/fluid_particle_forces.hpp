// The only place that knows both fluid and grains (SPEC §5, paper eq. 2.9): buoyancy, pressure gradient,
// added mass and drag on every grain, and the same drag and added-mass forces back on the fluid slabs.
#pragma once

#include <exception>
#include <vector>

#include "sheetflow/coupling/drag_law.hpp"
#include "sheetflow/coupling/slab_concentration.hpp"
#include "sheetflow/fluid/fluid_column.hpp"
#include "sheetflow/fluid/free_stream.hpp"
#include "sheetflow/parallel/body_split.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

// Which fluid velocity a grain feels (and which slabs its drag and added-mass reaction go to).
enum class FluidVelocityAtGrain {
  cm_slab,       // that of the slab holding its CM (the paper's rule, SPEC §5)
  interpolated,  // linear in z between the centres of the two slabs around its CM; its reaction shared alike
};

struct CouplingSettings {
  double added_mass_coefficient = 0.5;  // c_m (Batchelor 1967)
  // Slab concentrations are capped here for the fluid fraction and c* (the CM rule can overfill a slab;
  // c* diverges at c ≈ 0.791).
  double concentration_cap = 0.74;
  ConcentrationRule rule = ConcentrationRule::centre_of_mass;
  FluidVelocityAtGrain velocity_at_grain = FluidVelocityAtGrain::cm_slab;
};

class FluidCoupling {
 public:
  FluidCoupling(FluidColumn column, FreeStream free_stream, const CouplingSettings& settings);

  // Gives every mobile body the translational inverse mass 1/((ρ_s + c_m ρ) V): eq. 2.9 with its du_s/dt
  // added-mass term moved to the left (SPEC §5). Idempotent (computed from the body mass and volume).
  void attach(World& w);

  // One exchange of momentum for time t_s, after contacts and gravity are in (SPEC §5, eq. 2.9): buoyancy
  // −ρ V g (g the world gravity, tilted for a bed slope), pressure gradient ρ V G x̂, drag β (u − u_s) and
  // added mass ρ V c_m ∂u_k/∂t x̂ from the body's CM slab k (or, with velocity_at_grain = interpolated, from
  // u and ∂u/∂t interpolated between the two slab centres around the CM). With dt_s > 0 the fluid advances by dt_s in the
  // same call, implicitly in the grains' drag and added-mass reaction (so that a packed slab cannot make it
  // unstable), and the grains then feel the new u_k and ∂u_k/∂t: what they gain the fluid loses, exactly.
  // G is the mean of dU∞/dt over (t_s − dt_s, t_s], so that a frictionless fluid follows U∞ exactly. With
  // dt_s = 0 (forces re-evaluated without a step) the fluid stays as it is. Fixed bodies take no force but
  // drag the fluid as obstacles. threads: OpenMP threads over the bodies, in the parts of `split` (the
  // integrator's) if given, else an even cut.
  void exchange(World& w, double t_s, double dt_s, int threads = 1, const BodySplit* split = nullptr);
  // exchange() in parts, for a step that runs in its own parallel region: prepare_exchange on one thread
  // before the region (throws on a bad state); concentration_part on every thread of the team (`threads` of
  // them; it needs the bodies' new positions only, not their forces); after a barrier, sum_concentration on
  // one thread; forces_part on every thread once the sum is in (it holds barriers; false if the fluid solve
  // failed or a body of this part got a non-finite force); finish_exchange on one thread after the region
  // (throws what the parts found). The slab sums are added in thread order whatever the schedule.
  void prepare_exchange(World& w, double t_s, double dt_s, int threads);
  void concentration_part(const World& w, const ThreadPart& me, const BodySplit* split);
  void sum_concentration();
  bool forces_part(World& w, double t_s, double dt_s, const ThreadPart& me, const BodySplit* split);
  void finish_exchange(const World& w);

  // Still water until t_s, then the free stream from its own t = 0 (a bed settles before the wave).
  void start_forcing_at(double t_s) { free_stream_ = free_stream_.starting_at(t_s); }

  const FluidColumn& column() const { return column_; }
  const FreeStream& free_stream() const { return free_stream_; }
  const CouplingSettings& settings() const { return s_; }
  // Uncapped slab concentrations of the last exchange.
  const std::vector<double>& raw_concentration() const { return raw_c_; }
  // x force of the fluid on the fixed bodies in the last exchange (N): momentum leaving through the bed.
  double force_on_fixed_bodies_N() const { return fixed_force_x_; }

 private:
  friend struct CheckpointAccess;  // io/checkpoint.cpp: exact save and restore
  // drag_of_ from d_n_ (after attach, and after a checkpoint restores d_n_).
  void derive_drag_constants();
  // into = the per-thread slab sums `part` ([thread][slab]) added in thread order.
  void sum_parts(std::vector<double>& into, const std::vector<double>& part) const;
  // The two passes of exchange() for FluidVelocityAtGrain::interpolated (coupling/interpolated_exchange.cpp).
  void first_pass_interpolated(World& w, std::size_t i0, std::size_t i1, double* source, double* inertia,
                               double* drag, double* inertia_up, double* drag_up);
  void second_pass_interpolated(World& w, std::size_t i0, std::size_t i1, double& fixed_x, std::size_t& bad) const;
  FluidColumn column_;
  FreeStream free_stream_;
  CouplingSettings s_;
  std::vector<double> raw_c_, source_, inertia_, drag_, dudt_, previous_u_;
  std::vector<double> correction_;  // c* of each slab in this exchange
  std::vector<double> d_n_;    // volume-equivalent diameter of each body, m
  std::vector<GrainDrag> drag_of_;  // each body's drag-law constants
  std::vector<double> beta_;   // drag factor β of each body in this exchange, kg/s
  std::vector<std::size_t> slab_;  // CM slab of each body in this exchange; interpolated: the lower of its two
  std::vector<double> upper_weight_;  // interpolated: the weight of slab_ + 1 (0: slab_ alone)
  std::vector<double> inertia_up_, drag_up_;  // interpolated: the grain terms between slabs k and k + 1
  double fixed_force_x_ = 0.0;
  double pressure_gradient_ = 0.0;  // G of the last exchange, m/s^2
  // Per-thread slab sums of the concentration and of pass 1 ([thread][slab]), fluid force on fixed bodies and first body with a
  // non-finite force of pass 2 ([thread]); kept between exchanges.
  std::vector<double> part_c_, part_source_, part_inertia_, part_drag_, part_fixed_x_, part_inertia_up_, part_drag_up_;
  std::vector<std::size_t> bad_body_;
  std::size_t parts_ = 1;           // threads of the exchange under way
  std::exception_ptr failure_;      // what the fluid solve threw inside the parallel region
};

}  // namespace sheetflow
