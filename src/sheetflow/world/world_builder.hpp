// Adds bodies made of CompositeShape grains to a World, filling the body and ball arrays.
#pragma once

#include <cstdint>

#include "sheetflow/shape/composite_shape.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

struct BodyInit {
  Vec3 position{};          // centre of mass, m
  Quat orientation{};       // body -> world
  Vec3 velocity{};          // m/s
  Vec3 angular_velocity{};  // world frame, rad/s
  bool frozen = false;      // fixed in space (infinite mass)
};

// Appends one body; returns its index. The body frame is principal with the symmetry axis along z,
// ball 1 (the larger) towards -z.
std::uint32_t add_body(World& world, const CompositeShape& shape, double density_kg_per_m3, const BodyInit& init);

// Recomputes ball world positions, world angular velocities and body axes from the body state.
void update_derived_state(World& world);
void update_derived_state(World& world, std::size_t body);

// The world centres of body i's balls at position x, orientation q (with axis = R(q) e_z).
inline void place_balls(World& w, std::size_t i, const Vec3& x, const Quat& q, const Vec3& axis) {
  const auto& b = w.bodies;
  const std::uint32_t end = b.first_ball[i] + b.ball_count[i];
  for (std::uint32_t k = b.first_ball[i]; k < end; ++k) {
    // The balls of a composite sit on its symmetry axis (a sphere's at its centre): no full rotation needed.
    const Vec3& o = w.balls.offset[k];
    w.balls.position[k] = x + (o.x == 0.0 && o.y == 0.0 ? o.z * axis : rotate(q, o));
  }
}

// update_derived_state for one body whose new centre x, orientation q and body-frame angular momentum L (just
// computed, still in registers) are given: the integrator's drift calls this rather than reading back what it
// stored.
inline void set_derived_state(World& w, std::size_t i, const Vec3& x, const Quat& q, const Vec3& L) {
  auto& b = w.bodies;
  b.angular_velocity[i] = angular_velocity_from(q, b.inv_inertia[i], L);
  const Vec3 axis = body_z_axis(q);
  b.axis[i] = axis;
  place_balls(w, i, x, q, axis);
}

}  // namespace sheetflow
