// The simulation state as plain structure-of-arrays data: bodies, their balls, walls, box and gravity.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "sheetflow/math/quaternion.hpp"
#include "sheetflow/math/vec3.hpp"

namespace sheetflow {

// The minimum-image map of a box, with the inverse lengths kept so that hot loops multiply, not divide.
struct PeriodicImage {
  double lx, ly, inv_lx, inv_ly;
  Vec3 operator()(Vec3 d) const {
    d.x -= lx * std::nearbyint(d.x * inv_lx);
    d.y -= ly * std::nearbyint(d.y * inv_ly);
    return d;
  }
};

// Periodic in x and y, bounded in z; lo <= position < hi.
struct Box {
  Vec3 lo{0.0, 0.0, 0.0};
  Vec3 hi{1.0, 1.0, 1.0};

  double length_x() const { return hi.x - lo.x; }
  double length_y() const { return hi.y - lo.y; }
  double plan_area() const { return length_x() * length_y(); }
  // Minimum-image displacement in the periodic directions x and y.
  Vec3 minimum_image(Vec3 d) const { return image()(d); }
  PeriodicImage image() const { return {length_x(), length_y(), 1.0 / length_x(), 1.0 / length_y()}; }
  // Wraps x and y into [lo, hi).
  Vec3 wrap(Vec3 p) const {
    if (p.x >= lo.x && p.x < hi.x && p.y >= lo.y && p.y < hi.y) return p;  // the common case: no division
    const double lx = length_x(), ly = length_y();
    p.x -= lx * std::floor((p.x - lo.x) / lx);
    p.y -= ly * std::floor((p.y - lo.y) / ly);
    if (p.x >= hi.x) p.x = lo.x;  // floor round-off at the upper edge
    if (p.y >= hi.y) p.y = lo.y;
    return p;
  }
};

// An infinite plane; bodies are kept on the side the unit normal points to.
struct Wall {
  Vec3 point{};
  Vec3 normal{0.0, 0.0, 1.0};
};

// A body with I1 = I2 (a symmetric top about its z axis: every composite grain, and a sphere) carries its
// angular momentum in the world frame: the torque-free flow of such a body is two exact turns whatever the
// frame, and in the world frame its kicks and drifts need no rotation of a vector (docs/MODEL.md). Any other
// body carries it in its body (principal) frame.
inline bool has_axisymmetric_inertia(const Vec3& inv_inertia) { return inv_inertia.x == inv_inertia.y; }

// The symmetric top's (I1 = I2) omega from its world body axis: L / I1 + L3 (1/I3 - 1/I1) axis (rad/s). Its
// multiply-adds written out (mul_add), as the integrator's eight-at-a-time kick has them.
inline Vec3 top_angular_velocity(const Vec3& axis, const Vec3& inv_inertia, const Vec3& L) {
  const double ia = inv_inertia.x;
  if (inv_inertia.z == ia) return ia * L;  // a sphere: the same value, without the axis
  const double spin = (inv_inertia.z - ia) * mul_add(L.z, axis.z, mul_add(L.x, axis.x, L.y * axis.y));
  return {mul_add(spin, axis.x, ia * L.x), mul_add(spin, axis.y, ia * L.y), mul_add(spin, axis.z, ia * L.z)};
}

// omega = R(q) I^-1 L_body; for I1 = I2, L_world / I1 + L3 (1/I3 - 1/I1) axis with L3 = L_world . axis (rad/s).
inline Vec3 angular_velocity_from(const Quat& q, const Vec3& inv_inertia, const Vec3& L) {
  if (!has_axisymmetric_inertia(inv_inertia)) return rotate(q, hadamard(inv_inertia, L));
  if (inv_inertia.z == inv_inertia.x) return inv_inertia.x * L;  // no axis needed (top_angular_velocity)
  return top_angular_velocity(body_z_axis(q), inv_inertia, L);
}

// The angular momentum to carry (above) for a body-frame one: R(q) L_body if I1 = I2, else L_body itself.
inline Vec3 carried_angular_momentum(const Quat& q, const Vec3& inv_inertia, const Vec3& l_body) {
  return has_axisymmetric_inertia(inv_inertia) ? rotate(q, l_body) : l_body;
}

// Rigid bodies. Position is the centre of mass; orientation maps body (principal) frame to world.
// Frozen bodies (inv_mass = 0) never move and act as walls of infinite mass (fixed balls).
struct Bodies {
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s
  std::vector<Quat> orientation;       // body -> world
  std::vector<Vec3> angular_momentum;  // kg m^2/s; world frame if I1 = I2 (above), else body frame
  std::vector<double> mass;            // kg
  std::vector<double> inv_mass;        // 1/kg (0 for frozen bodies)
  std::vector<Vec3> inv_inertia;       // principal, body frame, 1/(kg m^2)
  std::vector<double> volume;          // m^3
  std::vector<std::uint32_t> shape;    // index into World::shapes (for output and fluid coupling)
  std::vector<std::uint32_t> first_ball, ball_count;
  // Per-step accumulators and derived state (recomputed, never integrated).
  std::vector<Vec3> force, torque;     // world frame, N and N m
  std::vector<Vec3> angular_velocity;  // world frame, rad/s
  std::vector<Vec3> axis;              // world direction of the body z (symmetry) axis

  std::size_t size() const { return position.size(); }
  bool frozen(std::size_t i) const { return inv_mass[i] == 0.0; }
  bool axisymmetric(std::size_t i) const { return has_axisymmetric_inertia(inv_inertia[i]); }
  // The world angular velocity the angular momentum implies (rad/s).
  Vec3 angular_velocity_of(std::size_t i) const {
    return angular_velocity_from(orientation[i], inv_inertia[i], angular_momentum[i]);
  }
  // The angular momentum in the body frame and in the world frame, whichever is carried (kg m^2/s).
  Vec3 body_frame_angular_momentum(std::size_t i) const {
    return axisymmetric(i) ? rotate_inverse(orientation[i], angular_momentum[i]) : angular_momentum[i];
  }
  Vec3 world_frame_angular_momentum(std::size_t i) const {
    return axisymmetric(i) ? angular_momentum[i] : rotate(orientation[i], angular_momentum[i]);
  }
};

// Balls. Each belongs to one body; its centre is the body position plus the rotated body-frame offset.
struct Balls {
  std::vector<std::uint32_t> body;
  std::vector<Vec3> offset;     // from the body's centre of mass, body frame, m
  std::vector<double> radius;   // m
  // Hidden-cap filter (SPEC §3): a contact point p on this ball counts only when
  // cap_side * (axis . (p - body position) - cap_plane) >= 0. cap_side = 0 disables the test.
  std::vector<std::int8_t> cap_side;
  std::vector<double> cap_plane;  // height of the joining plane above the CM along the axis, m
  std::vector<Vec3> position;     // world, recomputed from the bodies every step, not wrapped

  std::size_t size() const { return body.size(); }
};

// Shape and density of each body (index = Bodies::shape; one record per body, so polydisperse beds need no lookup).
struct ShapeRecord {
  double r1 = 0.0, r2 = 0.0, gamma2 = 0.0;  // m, m, rad (gamma2 = 0: sphere of radius r1)
  double density = 0.0;                      // kg/m^3
};

struct World {
  Box box;
  Vec3 gravity{0.0, 0.0, -9.81};  // m/s^2
  std::vector<Wall> walls;
  Bodies bodies;
  Balls balls;
  std::vector<ShapeRecord> shapes;
  double time = 0.0;           // s
  std::uint64_t step = 0;
};

}  // namespace sheetflow
