// NaN/Inf detection over the body state.
#include "sheetflow/engine/state_check.hpp"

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
        << "Raise time.steps_per_contact or lower material.normal_stiffness_N_per_m.";
      return m.str();
    }
  }
  return std::nullopt;
}

}  // namespace sheetflow
