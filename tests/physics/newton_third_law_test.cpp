// Shows Newton's third law for the contact forces (SPEC §2-§3): in a dense random heap of spheres and composites,
// moving and spinning, with no gravity and no walls, the contact forces and their torques about the origin sum to
// zero at every step, with the hidden-cap filter on and off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "../testing/scene.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double R = 1.0e-3;

// 80 bodies thrown into a cube of side 8 R in the middle of a 40 R box: heavily overlapping, nowhere near a
// periodic face, so that torques about the origin need no minimum image.
World random_heap(std::mt19937_64& rng) {
  World w = testing::empty_world({-20.0 * R, -20.0 * R, -20.0 * R}, {20.0 * R, 20.0 * R, 20.0 * R});
  const CompositeShape shapes[] = {CompositeShape::sphere(R), testing::beach_sand(R), CompositeShape::sphere(0.6 * R),
                                   CompositeShape(0.8 * R, 0.8 * R, pi), CompositeShape(R, 0.3 * R, 0.3 * pi)};
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g;
  for (int k = 0; k < 80; ++k) {
    BodyInit init;
    init.position = 4.0 * R * Vec3{u(rng), u(rng), u(rng)};
    init.orientation = testing::random_orientation(rng);
    init.velocity = 0.3 * Vec3{g(rng), g(rng), g(rng)};
    init.angular_velocity = 200.0 * Vec3{g(rng), g(rng), g(rng)};
    add_body(w, shapes[k % 5], 2650.0, init);
  }
  return w;
}

TEST(ContactForces, ObeyNewtonsThirdLawForForcesAndTorques) {
  for (const bool filter : {true, false}) {
    std::mt19937_64 rng(99);
    LinearSpringDashpotParams p;
    p.normal_stiffness = 2.0e3;
    p.friction = 0.4;
    Simulation s(random_heap(rng), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{2.0e-6, 0.2 * R, {filter}});
    double worst_force = 0.0, worst_torque = 0.0;
    std::uint64_t contacts = 0, dropped = 0;
    for (int k = 0; k < 40; ++k) {
      s.step();
      const auto& b = s.world().bodies;
      Vec3 f{}, t{};
      double f_scale = 0.0, t_scale = 0.0;
      for (std::size_t i = 0; i < b.size(); ++i) {
        f += b.force[i];
        t += b.torque[i] + cross(b.position[i], b.force[i]);
        f_scale += norm(b.force[i]);
        t_scale += norm(b.torque[i]) + norm(b.position[i]) * norm(b.force[i]);
      }
      worst_force = std::max(worst_force, norm(f) / f_scale);
      worst_torque = std::max(worst_torque, norm(t) / t_scale);
      contacts = std::max(contacts, s.contact_stats().contacts);
      dropped = std::max(dropped, s.contact_stats().hidden_dropped);
    }
    std::printf(
        "heap, filter %s: up to %llu contacts (%llu dropped): max |sum F| / sum |F| = %.1e, "
        "max |sum (T + x x F)| / sum |.| = %.1e\n",
        filter ? "on" : "off", static_cast<unsigned long long>(contacts), static_cast<unsigned long long>(dropped),
        worst_force, worst_torque);
    EXPECT_GT(contacts, 100u);
    EXPECT_LT(worst_force, 1e-13);
    EXPECT_LT(worst_torque, 1e-13);
  }
}

}  // namespace
}  // namespace sheetflow
