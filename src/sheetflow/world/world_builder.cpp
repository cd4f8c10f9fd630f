// Builds bodies and balls from composite shapes; keeps ball and angular-velocity caches in step.
#include "sheetflow/world/world_builder.hpp"

#include <stdexcept>

namespace sheetflow {

namespace {

void push_ball(World& w, std::uint32_t body, Vec3 offset, double radius, std::int8_t cap_side, double cap_plane) {
  w.balls.body.push_back(body);
  w.balls.offset.push_back(offset);
  w.balls.radius.push_back(radius);
  w.balls.cap_side.push_back(cap_side);
  w.balls.cap_plane.push_back(cap_plane);
  w.balls.position.push_back({});
}

}  // namespace

std::uint32_t add_body(World& w, const CompositeShape& shape, double density, const BodyInit& init) {
  if (!(density > 0.0)) throw std::invalid_argument("body density must be positive (kg/m^3)");
  auto& b = w.bodies;
  const auto id = static_cast<std::uint32_t>(b.size());
  const double mass = shape.mass(density);
  // A sphere's three moments are equal exactly (2/5 m r^2), not to round-off: the integrator turns bodies of
  // isotropic inertia exactly about omega instead of splitting the rotation.
  const Vec3 inertia = shape.is_sphere() ? Vec3{1.0, 1.0, 1.0} * (0.4 * mass * shape.r1() * shape.r1())
                                         : shape.inertia_cm(density);
  const Quat q = normalized(init.orientation);

  b.position.push_back(init.position);
  b.velocity.push_back(init.frozen ? Vec3{} : init.velocity);
  b.orientation.push_back(q);
  // The frame of the angular momentum follows the inertia (Bodies: the world frame if I1 = I2).
  const Vec3 l_body = hadamard(inertia, rotate_inverse(q, init.angular_velocity));
  b.angular_momentum.push_back(init.frozen ? Vec3{} : carried_angular_momentum(q, inertia, l_body));
  b.mass.push_back(mass);
  b.inv_mass.push_back(init.frozen ? 0.0 : 1.0 / mass);
  b.inv_inertia.push_back(init.frozen ? Vec3{} : Vec3{1.0 / inertia.x, 1.0 / inertia.y, 1.0 / inertia.z});
  b.volume.push_back(shape.volume());
  b.shape.push_back(static_cast<std::uint32_t>(w.shapes.size()));
  w.shapes.push_back({shape.r1(), shape.r2(), shape.gamma2(), density});
  b.first_ball.push_back(static_cast<std::uint32_t>(w.balls.size()));
  b.force.push_back({});
  b.torque.push_back({});
  b.angular_velocity.push_back(init.frozen ? Vec3{} : init.angular_velocity);
  b.axis.push_back(rotate(q, {0.0, 0.0, 1.0}));

  // Offsets from the CM: the disc frame puts the joining plane at z = 0 and the CM at z_cm.
  const double zcm = shape.z_cm();
  if (shape.is_sphere()) {
    push_ball(w, id, {0.0, 0.0, 0.0}, shape.r1(), 0, 0.0);
  } else {
    push_ball(w, id, {0.0, 0.0, shape.ball1_centre_z() - zcm}, shape.r1(), -1, -zcm);
    push_ball(w, id, {0.0, 0.0, shape.ball2_centre_z() - zcm}, shape.r2(), +1, -zcm);
  }
  b.ball_count.push_back(static_cast<std::uint32_t>(w.balls.size()) - b.first_ball.back());
  update_derived_state(w, id);
  return id;
}

void update_derived_state(World& w, std::size_t i) {
  const auto& b = w.bodies;
  set_derived_state(w, i, b.position[i], b.orientation[i], b.angular_momentum[i]);
}

void update_derived_state(World& w) {
  for (std::size_t i = 0; i < w.bodies.size(); ++i) update_derived_state(w, i);
}

}  // namespace sheetflow
