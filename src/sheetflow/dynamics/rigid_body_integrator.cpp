// Velocity Verlet + NO_SQUISH free-rotor splitting (SPEC §2).
#include "sheetflow/dynamics/rigid_body_integrator.hpp"

#include <cmath>

#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {

void kick(Bodies& b, double h) {
  const std::size_t n = b.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (b.inv_mass[i] == 0.0) continue;
    b.velocity[i] += b.force[i] * (b.inv_mass[i] * h);
    b.angular_momentum[i] += rotate_inverse(b.orientation[i], b.torque[i]) * h;
  }
}

void rotate_about_principal_axis(Quat& q, Vec3& L, const Vec3& inv_inertia, int k, double tau) {
  // The body turns by phi about its axis k; the world angular momentum is unchanged, so its body-frame
  // components turn by -phi about the same axis. One sin/cos pair of phi/2 serves both (double-angle identities).
  const double half = 0.5 * L[k] * inv_inertia[k] * tau;
  const double ch = std::cos(half), sh = std::sin(half);
  const double c = ch * ch - sh * sh, s = 2.0 * sh * ch;
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const double li = L[i], lj = L[j];
  L[i] = c * li + s * lj;
  L[j] = -s * li + c * lj;
  Quat turn{ch, 0.0, 0.0, 0.0};
  (k == 0 ? turn.x : k == 1 ? turn.y : turn.z) = sh;
  q = q * turn;
}

void drift(World& w, double dt) {
  auto& b = w.bodies;
  const double half = 0.5 * dt;
  const std::size_t n = b.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (b.inv_mass[i] == 0.0) continue;
    b.position[i] = w.box.wrap(b.position[i] + b.velocity[i] * dt);
    Quat& q = b.orientation[i];
    Vec3& L = b.angular_momentum[i];
    const Vec3& inv_i = b.inv_inertia[i];
    rotate_about_principal_axis(q, L, inv_i, 2, half);
    rotate_about_principal_axis(q, L, inv_i, 1, half);
    rotate_about_principal_axis(q, L, inv_i, 0, dt);
    rotate_about_principal_axis(q, L, inv_i, 1, half);
    rotate_about_principal_axis(q, L, inv_i, 2, half);
    // Round-off drift of |q| is removed; the splitting itself keeps |q| = 1 exactly.
    q = normalized(q);
    update_derived_state(w, i);
  }
}

}  // namespace sheetflow
