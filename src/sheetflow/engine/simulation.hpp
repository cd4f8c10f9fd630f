// The step loop's owner: a World plus the contact machinery, advanced one time step at a time (SPEC §2-§3).
#pragma once

#include <cstdint>
#include <optional>
#include <type_traits>
#include <variant>
#include <vector>

#include "sheetflow/contact/contact_forces.hpp"
#include "sheetflow/contact/laws/hertz_mindlin.hpp"
#include "sheetflow/contact/laws/linear_spring_dashpot.hpp"
#include "sheetflow/contact/neighbour_list.hpp"
#include "sheetflow/parallel/body_split.hpp"
#include "sheetflow/coupling/fluid_particle_forces.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

// Contact laws selectable at run time; the step dispatches once per step, never per contact.
using ContactLaw = std::variant<LinearSpringDashpot, HertzMindlin>;

struct EngineOptions {
  double dt = 0.0;               // s
  double skin = 0.0;             // Verlet skin, m
  ContactOptions contact;
  // OpenMP threads of the step. Results are repeatable bit for bit for a given count; other counts differ
  // by round-off in the contact-force sums (and so, in a chaotic bed, in detail but not in statistics).
  int threads = 1;
  // threads > 1: the whole step in one parallel region, its passes separated by barriers (false: each pass
  // opens its own region, as before session 17). The same arithmetic in the same order either way, bit for
  // bit; one region starts the team once per step instead of seven times (docs/PERFORMANCE.md, session 17).
  bool one_region_per_step = true;
};

struct Energies {
  double translational = 0.0;  // J
  double rotational = 0.0;     // J
  double potential = 0.0;      // gravitational, J, relative to z = 0
  double total() const { return translational + rotational + potential; }
};

class Simulation {
 public:
  // With a fluid, the grains are coupled to it (SPEC §5) and it advances with them.
  Simulation(World world, ContactLaw law, const EngineOptions& options, std::optional<FluidCoupling> fluid = {});

  // Advances by one time step dt: half kick, drift, neighbour update, forces (gravity, contacts, fluid),
  // fluid step, half kick.
  void step();
  void run_steps(std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) step();
  }

  World& world() { return world_; }
  const World& world() const { return world_; }
  const EngineOptions& options() const { return options_; }
  // EngineOptions::one_region_per_step after construction (benchmarks and tests compare the two; the same bits).
  void set_one_region_per_step(bool on) { options_.one_region_per_step = on; }
  const ContactStats& contact_stats() const { return stats_; }
  // From now on, keep the grains' solid volume flux, sum of V_i v_i over the mobile bodies (m^3 m/s), at the end
  // of every step: with threads, each sums its own bodies inside the step (a pass over state in its own cache)
  // and the parts are added in thread order, instead of one thread reading every body after the step.
  void keep_solid_volume_flux();
  // That flux at the end of the last step, or at keep_solid_volume_flux() if no step has come since (a world
  // edited from outside is not summed again before the next step).
  Vec3 solid_volume_flux() const { return solid_volume_flux_; }
  const NeighbourList& neighbours() const { return list_; }
  Energies energies() const;
  const FluidCoupling* fluid() const { return fluid_ ? &*fluid_ : nullptr; }
  FluidCoupling* fluid() { return fluid_ ? &*fluid_ : nullptr; }
  bool has_balls() const { return world_.balls.size() > 0; }
  // Recomputes forces for the current state (after the world was edited from outside, e.g. gravity tilted),
  // leaving the tangential springs as they are: calling it twice changes nothing.
  void refresh_forces();

 private:
  friend struct CheckpointAccess;  // io/checkpoint.cpp: exact save and restore
  // step_dt: the step the forces end (dt; 0 when only re-evaluating: springs and fluid do not advance);
  // t_s: the time the forces are for.
  void compute_forces(double step_dt, double t_s);
  // step() with threads > 1 and one_region_per_step.
  void step_in_one_region();
  // f.template operator()<Rolling>(law) with the case's law, once per call (never per contact); Rolling only with
  // the linear law (the case reader refuses rolling resistance with the Hertz law).
  template <class F>
  decltype(auto) with_contact_law(F&& f) const {
    return std::visit(
        [&](const auto& law) -> decltype(auto) {
          if constexpr (std::is_same_v<std::decay_t<decltype(law)>, LinearSpringDashpot>)
            if (rolling_) return f.template operator()<true>(law);
          return f.template operator()<false>(law);
        },
        law_);
  }
  // Cuts the bodies between the threads by mobile count (again after the world was edited or restored).
  void plan_body_split();

  World world_;
  ContactLaw law_;
  bool rolling_ = false;  // the law resists rolling: the contact loop adds rolling moments
  EngineOptions options_;
  NeighbourList list_;
  WallHistory wall_history_;
  ContactScratch contact_scratch_;
  BodySplit body_split_;
  ContactStats stats_;
  bool keep_flux_ = false;
  Vec3 solid_volume_flux_{};
  std::vector<Vec3> flux_parts_;  // [thread]
  std::optional<FluidCoupling> fluid_;
};

}  // namespace sheetflow
