// Time-reversible rigid-body integrator: velocity Verlet for translation, NO_SQUISH splitting for rotation.
#pragma once

#include <cstddef>

#include "sheetflow/parallel/body_split.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

// Half kick: v += F/M h and angular momentum += T h (world frame: a body with I1 = I2, every grain) or
// += R^T T h (body frame: any other body; Bodies), for every mobile body.
// threads > 1 splits the bodies between OpenMP threads (by `split` if given, else evenly); every body is
// independent, so the result is the same. refresh_angular_velocity: also set the world angular velocity from
// the new angular momentum.
void kick(Bodies& bodies, double h, int threads = 1, bool refresh_angular_velocity = false,
          const BodySplit* split = nullptr);
// The half kick of bodies [begin, end) only, on the calling thread (a thread's part inside a parallel region).
void kick_range(Bodies& bodies, double h, bool refresh_angular_velocity, std::size_t begin, std::size_t end);

// Drift by dt: x += v dt (wrapped into the periodic box) and the free rotation of each body. A body of any
// inertia turns by the symmetric splitting R3(dt/2) R2(dt/2) R1(dt) R2(dt/2) R3(dt/2) of Miller et al. (2002,
// J. Chem. Phys. 116, 8649), each factor an exact rotation about a principal axis, so |q| = 1 and the map is
// symplectic and time-reversible. Where the inertia allows it exactly the flow is closed-form instead: one turn
// about L for a sphere (I1 = I2 = I3), a turn about L and one about the axis for a symmetric top (I1 = I2,
// every composite grain), both exact rotations too. Refreshes ball positions and world angular velocities.
// Threads as for kick.
void drift(World& world, double dt, int threads = 1, const BodySplit* split = nullptr);
// The drift of bodies [begin, end) only, on the calling thread.
void drift_range(World& world, double dt, std::size_t begin, std::size_t end);

// kick(h) then drift(dt) of every mobile body (without refreshing omega: the drift sets it), the same bits as
// the two calls. Threads as for kick.
void kick_and_drift(World& world, double h, double dt, int threads = 1, const BodySplit* split = nullptr);
// The same for bodies [begin, end) only, on the calling thread.
void kick_and_drift_range(World& world, double h, double dt, std::size_t begin, std::size_t end);

// The splitting R3(dt/2) R2(dt/2) R1(dt) R2(dt/2) R3(dt/2) of one body's free rotation by dt, whatever its
// inertia (the general path of drift; exposed for tests).
void split_free_rotation_step(Quat& q, Vec3& angular_momentum_body, const Vec3& inv_inertia, double dt);

// One free-rotor sub-rotation about principal axis k by tau (exposed for tests).
void rotate_about_principal_axis(Quat& q, Vec3& angular_momentum_body, const Vec3& inv_inertia, int k, double tau);

}  // namespace sheetflow
