// The tangential spring of both contact laws: kept in the current tangent plane, stretched by the slip, and
// capped by Coulomb friction (Cundall & Strack 1979; SPEC §3).
#pragma once

#include <cmath>

#include "sheetflow/math/vec3.hpp"

namespace sheetflow {

// spring: tangential displacement (m), updated in place; n: unit normal; vt: tangential slip velocity (m/s);
// kt (N/m) and gamma_t (kg/s): the spring's stiffness and damping; cap = mu F_n (N). Returns the tangential
// force (N). Branch-free (both sides of each choice computed, one selected), so that a loop of contacts
// vectorizes; the selected values are those of the plain if/else form.
inline Vec3 coulomb_capped_spring(Vec3& spring, const Vec3& n, const Vec3& vt, double kt, double gamma_t, double cap,
                                  double dt) {
  // Keep the spring in the current tangent plane, with its length (the contact frame turns).
  const double s_old2 = norm2(spring);
  Vec3 s = spring - dot(spring, n) * n;
  const double s_new2 = norm2(s);
  const bool turned = s_new2 > 0.0;
  const double stretch = std::sqrt(s_old2 / (turned ? s_new2 : 1.0));
  s *= turned ? stretch : 1.0;
  s += vt * dt;

  Vec3 ft = -kt * s - gamma_t * vt;
  const double ft2 = norm2(ft);
  // Sliding: the force sits on the Coulomb cone and the spring is set to match it.
  const bool sliding = ft2 > cap * cap;
  const double shrink = cap / std::sqrt(sliding ? ft2 : 1.0);
  ft *= sliding ? shrink : 1.0;
  spring = select(sliding, -(ft + gamma_t * vt) / (kt > 0.0 ? kt : 1.0), s);
  return ft;
}

}  // namespace sheetflow
