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

}  // namespace sheetflow
