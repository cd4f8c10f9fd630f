// Run-time guards over the body state and the fluid column.
#include "sheetflow/engine/state_check.hpp"

#include <cmath>
#include <sstream>

namespace sheetflow {

std::optional<std::string> find_non_finite_state(const World& w) {
  const auto& b = w.bodies;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const char* what = !is_finite(b.position[i])           ? "position"
                       : !is_finite(b.velocity[i])         ? "velocity"
                       : !is_finite(b.angular_momentum[i]) ? "angular momentum"
                                                           : nullptr;
    if (what) {
      std::ostringstream m;
      m << "body " << i << " has a non-finite " << what << " at step " << w.step << " (t = " << w.time
        << " s): the time step is probably too large for the stiffness, or bodies started overlapping. "
        << "Raise time.steps_per_contact or lower material.normal_stiffness_N_per_m (youngs_modulus_Pa with the "
           "Hertz law).";
      return m.str();
    }
  }
  return std::nullopt;
}

std::optional<std::string> find_unsound_state(const Simulation& sim, const SoundStateLimits& limits) {
  const World& w = sim.world();
  if (auto bad = find_non_finite_state(w)) return bad;
  std::ostringstream m;
  m << " at step " << w.step << " (t = " << w.time << " s): ";
  const std::string when = m.str();
  if (const FluidCoupling* f = sim.fluid()) {
    const auto u = f->column().velocity();
    for (std::size_t k = 0; k < u.size(); ++k)
      if (!std::isfinite(u[k])) {
        std::ostringstream o;
        o << "slab " << k << " of the fluid column has a non-finite velocity" << when
          << "the grains' drag or added mass is too strong for the time step. Raise time.steps_per_contact or "
             "lower time.dt_s.";
        return o.str();
      }
  }
  const double overlap = sim.contact_stats().max_overlap_ratio;
  if (overlap > limits.max_overlap_over_d) {
    std::ostringstream o;
    o << "a contact overlaps by " << overlap << " of a diameter" << when << "more than "
      << limits.max_overlap_over_d << ": the contacts are too soft for the impacts, or the time step too long. "
      << "Raise material.normal_stiffness_N_per_m (youngs_modulus_Pa with the Hertz law) or time.steps_per_contact.";
    return o.str();
  }
  const auto& b = w.bodies;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.frozen(i)) continue;
    const double z = b.position[i].z, v = norm(b.velocity[i]);
    std::ostringstream o;
    if (z < w.box.lo.z) {
      o << "body " << i << " is below the floor (z = " << z << " m)" << when
        << "it went through the base: raise material.normal_stiffness_N_per_m (youngs_modulus_Pa with the Hertz "
           "law) or time.steps_per_contact.";
    } else if (z > w.box.hi.z) {
      o << "body " << i << " is above the top of the box (z = " << z << " m)" << when
        << "it was thrown out (energy growing?): check the forcing and raise time.steps_per_contact.";
    } else if (v > limits.max_speed_m_per_s) {
      o << "body " << i << " moves at " << v << " m/s" << when << "faster than " << limits.max_speed_m_per_s
        << " m/s: the energy is blowing up. Raise time.steps_per_contact or lower material.normal_stiffness_N_per_m "
           "(youngs_modulus_Pa with the Hertz law).";
    } else {
      continue;
    }
    return o.str();
  }
  return std::nullopt;
}

}  // namespace sheetflow
