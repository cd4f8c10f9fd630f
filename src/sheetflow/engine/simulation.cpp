// One time step of the engine in velocity-Verlet order (SPEC §2).
#include "sheetflow/engine/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <type_traits>

#include "sheetflow/dynamics/gravity.hpp"
#include "sheetflow/dynamics/rigid_body_integrator.hpp"
#include "sheetflow/world/solid_volume_flux.hpp"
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
    stats_ = with_contact_law([&]<bool Rolling>(const auto& law) {
      return add_contact_forces<Rolling>(world_, list_, wall_history_, law, options_.contact, step_dt,
                                         &contact_scratch_, options_.threads, &body_split_);
    });
  // Last: the fluid's reaction needs each body's other forces; the fluid advances here in a step.
  if (fluid_) fluid_->exchange(world_, t, step_dt, options_.threads, &body_split_);
}

void Simulation::keep_solid_volume_flux() {
  keep_flux_ = true;
  solid_volume_flux_ = sheetflow::solid_volume_flux(world_.bodies, 0, world_.bodies.size());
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
  if (threads > 1 && options_.one_region_per_step) return step_in_one_region();
  kick_and_drift(world_, 0.5 * dt, dt, threads, &body_split_);
  if (has_balls()) list_.update(world_, threads, &body_split_);
  compute_forces(dt, world_.time + dt);
  kick(world_.bodies, 0.5 * dt, threads, /*refresh_angular_velocity=*/true, &body_split_);
  if (keep_flux_) solid_volume_flux_ = sheetflow::solid_volume_flux(world_.bodies, 0, world_.bodies.size());
  world_.time += dt;
  ++world_.step;
}

void Simulation::step_in_one_region() {
  const double dt = options_.dt, t = world_.time + dt;
  const int threads = options_.threads;
  const bool balls = has_balls();
  // On this thread, before the region: what the parts share (sizes, cuts, the fluid's forcing at t).
  const std::vector<std::size_t>* cuts = nullptr;
  if (balls)
    cuts = &detail::prepare_threaded_contacts(world_, list_, contact_scratch_, static_cast<std::size_t>(threads),
                                              &body_split_);
  if (fluid_) fluid_->prepare_exchange(world_, t, dt, threads);
  const std::size_t n = world_.bodies.size(), nb = world_.balls.size();
  if (keep_flux_) flux_parts_.assign(static_cast<std::size_t>(threads), Vec3{});
  std::atomic<bool> moved{false};
#pragma omp parallel num_threads(threads)
  {
    const ThreadPart me = this_thread_part();
    const std::size_t i0 = part_begin(&body_split_, me, n), i1 = part_end(&body_split_, me, n);
    // Kick and drift of this thread's bodies, then its balls' skin check.
    kick_and_drift_range(world_, 0.5 * dt, dt, i0, i1);
    if (balls && list_.moved_beyond_half_skin(world_, ball_part_begin(&body_split_, me, nb),
                                              ball_part_end(&body_split_, me, nb)))
      moved.store(true, std::memory_order_relaxed);
    // The slab concentrations depend on the new positions only: summed here, by the first thread while the
    // others go on to the contacts, whose barrier comes before the fluid forces read them.
    if (fluid_) fluid_->concentration_part(world_, me, &body_split_);
#pragma omp barrier
    if (moved.load(std::memory_order_relaxed)) {
      // Rare (a ball moved half the skin): each thread searches its part of the balls; the list is the same
      // for any thread count. Then the new cuts, on one thread.
      list_.rebuild_part(world_, me, &body_split_);
#pragma omp single
      list_.balanced_cuts(world_, static_cast<std::size_t>(threads), &body_split_);
    }
    if (fluid_ && me.index == 0) fluid_->sum_concentration();
    start_forces_with_gravity_range(world_, i0, i1);
    if (balls)
      with_contact_law([&]<bool Rolling>(const auto& law) {
        detail::threaded_contacts_part<Rolling>(world_, list_, wall_history_, law, options_.contact, dt,
                                                contact_scratch_, *cuts, me, &body_split_);
      });
    else if (fluid_) {
#pragma omp barrier
      // No contacts, so no barrier of theirs: the fluid forces wait here for the concentrations.
    }
    // The fluid's passes read and write this thread's bodies only, between its own barriers.
    // A part whose fluid forces failed is not kicked: finish_exchange throws, as exchange() would have before
    // the kick.
    const bool kick_part = !fluid_ || fluid_->forces_part(world_, t, dt, me, &body_split_);
    if (kick_part) kick_range(world_.bodies, 0.5 * dt, /*refresh_angular_velocity=*/true, i0, i1);
    if (keep_flux_) flux_parts_[me.index] = sheetflow::solid_volume_flux(world_.bodies, i0, i1);
  }
  if (balls) stats_ = detail::merged_contact_stats(contact_scratch_);
  if (keep_flux_) {
    solid_volume_flux_ = Vec3{};
    for (const Vec3& part : flux_parts_) solid_volume_flux_ += part;
  }
  if (fluid_) fluid_->finish_exchange(world_);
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
