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

}  // namespace sheetflow::testing
