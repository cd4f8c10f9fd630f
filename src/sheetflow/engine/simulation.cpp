// One time step of the engine in velocity-Verlet order (SPEC §2).
#include "sheetflow/engine/simulation.hpp"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

#include "sheetflow/dynamics/gravity.hpp"
#include "sheetflow/dynamics/rigid_body_integrator.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {

Simulation::Simulation(World world, ContactLaw law, const EngineOptions& options, std::optional<FluidCoupling> fluid)
    : world_(std::move(world)), law_(std::move(law)), options_(options), fluid_(std::move(fluid)) {
  if (!(options_.dt > 0.0)) throw std::invalid_argument("time step dt must be positive");
  if (options_.threads < 1) throw std::invalid_argument("the number of threads must be at least 1");
  double max_radius = 0.0;
  for (const double r : world_.balls.radius) max_radius = std::max(max_radius, r);
  if (max_radius <= 0.0 && !fluid_) throw std::invalid_argument("the world has no balls");
  rolling_ = std::visit([](const auto& l) { return l.rolling_friction() > 0.0; }, law_);
  if (max_radius > 0.0) list_.configure(world_, options_.skin, max_radius);
  if (rolling_) list_.keep_rolling_moments();
  wall_history_.resize(world_.walls.size(), world_.balls.size(), rolling_);
  if (fluid_) fluid_->attach(world_);
  update_derived_state(world_);
  if (has_balls()) list_.rebuild(world_);
  plan_body_split();
  compute_forces(0.0, world_.time);
}

void Simulation::plan_body_split() { body_split_.plan(world_.bodies, static_cast<std::size_t>(options_.threads)); }

void Simulation::compute_forces(double step_dt, double t) {
  start_forces_with_gravity(world_, options_.threads, &body_split_);
  if (has_balls())
    stats_ = std::visit(
      [&](const auto& law) {
        // Rolling resistance only with the linear law (the case reader refuses it with the Hertz law).
        if constexpr (std::is_same_v<std::decay_t<decltype(law)>, LinearSpringDashpot>)
          if (rolling_)
            return add_contact_forces<true>(world_, list_, wall_history_, law, options_.contact, step_dt,
                                            &contact_scratch_, options_.threads, &body_split_);
        return add_contact_forces(world_, list_, wall_history_, law, options_.contact, step_dt, &contact_scratch_,
                                  options_.threads, &body_split_);
      },
      law_);
  // Last: the fluid's reaction needs each body's other forces; the fluid advances here in a step.
  if (fluid_) fluid_->exchange(world_, t, step_dt, options_.threads, &body_split_);
}

void Simulation::refresh_forces() {
  update_derived_state(world_);
  plan_body_split();
  if (has_balls()) list_.update(world_);
  // The state has not advanced: evaluate the forces without adding another v_t dt to the springs.
  compute_forces(0.0, world_.time);
}

void Simulation::step() {
  const double dt = options_.dt;
  const int threads = options_.threads;
  // Kick and drift stay separate passes: fused, each body's work becomes one long dependency chain and the
  // core overlaps fewer bodies (measured slower, docs/PERFORMANCE.md).
  kick(world_.bodies, 0.5 * dt, threads, false, &body_split_);
  drift(world_, dt, threads, &body_split_);
  if (has_balls()) list_.update(world_, threads, &body_split_);
  compute_forces(dt, world_.time + dt);
  kick(world_.bodies, 0.5 * dt, threads, /*refresh_angular_velocity=*/true, &body_split_);
  world_.time += dt;
  ++world_.step;
}

Energies Simulation::energies() const {
  Energies e;
  const auto& b = world_.bodies;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.frozen(i)) continue;
    e.translational += 0.5 * b.mass[i] * norm2(b.velocity[i]);
    const Vec3 l = b.body_frame_angular_momentum(i);
    e.rotational += 0.5 * dot(l, hadamard(b.inv_inertia[i], l));
    e.potential -= b.mass[i] * dot(world_.gravity, b.position[i]);
  }
  return e;
}

}  // namespace sheetflow
