// Tiny scene-building helpers shared by the contact, dynamics and physics tests: empty worlds, the
// beach-sand grain, random orientations and an O(N^2) reference search over ball pairs.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "sheetflow/math/quaternion.hpp"
#include "sheetflow/math/vec3.hpp"
#include "sheetflow/shape/composite_shape.hpp"
#include "sheetflow/world/world.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow::testing {

// A world with box [lo, hi) (periodic in x, y), the given gravity and no bodies or walls.
inline World empty_world(const Vec3& lo, const Vec3& hi, const Vec3& gravity = {}) {
  World w;
  w.box.lo = lo;
  w.box.hi = hi;
  w.gravity = gravity;
  return w;
}

// The paper's beach-sand grain: R2/R1 = 1/2, gamma2 = 5 pi / 8 (SPEC §1).
inline CompositeShape beach_sand(double r1) {
  return CompositeShape(r1, 0.5 * r1, 5.0 * std::numbers::pi / 8.0);
}

// Uniformly distributed rotation (normalised 4-D Gaussian).
inline Quat random_orientation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return normalized(Quat{g(rng), g(rng), g(rng), g(rng)});
}

inline Vec3 random_unit_vector(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  const Vec3 v{g(rng), g(rng), g(rng)};
  return v / norm(v);
}

// A ball pair (a < b) found by brute force.
struct BallPair {
  std::uint32_t a = 0, b = 0;
  bool operator==(const BallPair&) const = default;
  auto operator<=>(const BallPair&) const = default;
};

// Every pair of balls of different bodies, not both frozen, whose minimum-image centre distance is below
// r_a + r_b + skin: the O(N^2) definition of the Verlet list (SPEC §3, detection).
inline std::vector<BallPair> brute_force_pairs(const World& w, double skin) {
  std::vector<BallPair> pairs;
  const auto& balls = w.balls;
  for (std::uint32_t a = 0; a < balls.size(); ++a) {
    for (std::uint32_t b = a + 1; b < balls.size(); ++b) {
      const std::uint32_t ba = balls.body[a], bb = balls.body[b];
      if (ba == bb || (w.bodies.frozen(ba) && w.bodies.frozen(bb))) continue;
      const double cut = balls.radius[a] + balls.radius[b] + skin;
      if (norm(w.box.minimum_image(balls.position[b] - balls.position[a])) < cut) pairs.push_back({a, b});
    }
  }
  return pairs;
}


// 60 beach-sand grains and spheres (radius r1 and 0.8 r1) thrown at one another above a floor, periodic in x
// and y: a small bed with many collisions and pair-list rebuilds.
inline World tumbling_grains(double r1) {
  World w = empty_world({0.0, 0.0, 0.0}, {16.0 * r1, 12.0 * r1, 40.0 * r1}, {0.0, 0.0, -9.81});
  w.walls.push_back(Wall{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int k = 0;
  for (int iz = 0; iz < 5; ++iz)
    for (int iy = 0; iy < 3; ++iy)
      for (int ix = 0; ix < 4; ++ix, ++k) {
        BodyInit init;
        init.position = {(ix + 0.5) * 4.0 * r1, (iy + 0.5) * 4.0 * r1, (iz + 0.6) * 3.8 * r1};
        init.orientation = random_orientation(rng);
        init.velocity = {1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng)};                  // m/s
        init.angular_velocity = {200.0 * u(rng), 200.0 * u(rng), 200.0 * u(rng)};  // rad/s
        add_body(w, k % 3 == 0 ? CompositeShape::sphere(0.8 * r1) : beach_sand(r1), 2650.0, init);
      }
  return w;
}


// 150 spheres and beach-sand grains dropped at random into a small periodic box on a floor, overlapping one
// another and the floor, moving and spinning: every kind of contact at once, and pairs between any two parts.
// Which bodies: every third a sphere of radius 0.8 r1 and the rest beach-sand grains (mixed); the same with
// spheres of radius r1 in place of the grains (two sizes of sphere); or beach-sand grains only.
enum class Crowd { mixed, spheres_only, grains_only };

inline World crowded_grains(double r1, std::uint64_t seed, Crowd crowd) {
  World w = empty_world({0.0, 0.0, 0.0}, {12.0 * r1, 12.0 * r1, 40.0 * r1}, {0.0, 0.0, -9.81});
  w.walls.push_back(Wall{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 150; ++k) {
    BodyInit init;
    init.position = {12.0 * r1 * u(rng), 12.0 * r1 * u(rng), 0.7 * r1 + 8.0 * r1 * u(rng)};
    init.orientation = random_orientation(rng);
    init.velocity = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};                          // m/s
    init.angular_velocity = {400.0 * u(rng) - 200, 400.0 * u(rng) - 200, 400.0 * u(rng) - 200};  // rad/s
    init.frozen = k % 25 == 0;  // a few fixed grains: pairs with one infinite mass
    const CompositeShape grain = crowd == Crowd::spheres_only ? CompositeShape::sphere(r1) : beach_sand(r1);
    add_body(w, k % 3 == 0 && crowd != Crowd::grains_only ? CompositeShape::sphere(0.8 * r1) : grain, 2650.0, init);
  }
  update_derived_state(w);
  return w;
}

inline World crowded_grains(double r1, std::uint64_t seed, bool spheres_only = false) {
  return crowded_grains(r1, seed, spheres_only ? Crowd::spheres_only : Crowd::mixed);
}

}  // namespace sheetflow::testing
