// Shows that with e = 1 and mu = 0 the contact forces are conservative (SPEC §2-§3): a dense random gas of
// spheres and composites between two walls of a periodic box keeps its total energy (kinetic + rotational +
// elastic) over thousands of collisions, and its momentum along the periodic x and y.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "../testing/scene.hpp"
#include "sheetflow/dynamics/time_step.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double R = 1.0e-3, rho = 2650.0, kn = 2.0e3;  // m, kg/m^3, N/m

// 200 bodies (spheres, beach-sand grains, dumbbells) on a jittered 6 x 6 x 6 lattice of 3 R spacing (wider
// than any body) between walls at z = 0 and z = 18 R: 11 % solid, random velocities ~0.5 m/s, spins ~300 rad/s.
World random_gas(std::mt19937_64& rng) {
  const double spacing = 3.0 * R, l = 6.0 * spacing;
  World w = testing::empty_world({0.0, 0.0, 0.0}, {l, l, l});
  w.walls.push_back({{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  w.walls.push_back({{0.0, 0.0, l}, {0.0, 0.0, -1.0}});
  const CompositeShape shapes[] = {CompositeShape::sphere(R), testing::beach_sand(R), CompositeShape::sphere(0.7 * R),
                                   CompositeShape(0.7 * R, 0.7 * R, 0.8 * pi)};
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g;
  for (int k = 0; k < 200; ++k) {
    BodyInit init;
    const Vec3 site{(k % 6 + 0.5) * spacing, (k / 6 % 6 + 0.5) * spacing, (k / 36 + 0.5) * spacing};
    init.position = site + 0.02 * R * Vec3{u(rng), u(rng), u(rng)};
    init.orientation = testing::random_orientation(rng);
    init.velocity = 0.5 * Vec3{g(rng), g(rng), g(rng)};
    init.angular_velocity = 300.0 * Vec3{g(rng), g(rng), g(rng)};
    add_body(w, shapes[k % 4], rho, init);
  }
  return w;
}

// Elastic energy 1/2 k_n delta^2 of every overlapping ball pair of different bodies and every ball-wall
// overlap (all ball pairs count: the hidden-cap filter is off), by brute force.
double elastic_energy(const World& w) {
  double e = 0.0;
  const auto& b = w.balls;
  for (std::size_t i = 0; i < b.size(); ++i) {
    for (std::size_t j = i + 1; j < b.size(); ++j) {
      if (b.body[i] == b.body[j]) continue;
      const double d = b.radius[i] + b.radius[j] - norm(w.box.minimum_image(b.position[j] - b.position[i]));
      if (d > 0.0) e += 0.5 * kn * d * d;
    }
    for (const Wall& wall : w.walls) {
      const double d = b.radius[i] - dot(b.position[i] - wall.point, wall.normal);
      if (d > 0.0) e += 0.5 * kn * d * d;
    }
  }
  return e;
}

Vec3 momentum(const World& w) {
  Vec3 p{};
  for (std::size_t i = 0; i < w.bodies.size(); ++i) p += w.bodies.mass[i] * w.bodies.velocity[i];
  return p;
}

struct GasRun {
  double max_energy_error = 0.0, final_energy_error = 0.0;
  double max_momentum_error = 0.0;  // |p_xy - p_xy(0)| / sum m |v|
  double collisions = 0.0;
};

GasRun run_gas(int steps) {
  std::mt19937_64 rng(2024);
  World w = random_gas(rng);
  LinearSpringDashpotParams p;
  p.normal_stiffness = kn;
  p.restitution = 1.0;
  p.friction = 0.0;
  const double tc = contact_duration(kn, 1.0, lightest_pair_reduced_mass(w.bodies));
  const double dt = tc / 50.0;
  Simulation s(std::move(w), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{dt, 0.3 * R, {false}});
  auto total = [&] { return s.energies().translational + s.energies().rotational + elastic_energy(s.world()); };
  const double e0 = total();
  const Vec3 p0 = momentum(s.world());
  double scale = 0.0;
  for (std::size_t i = 0; i < s.world().bodies.size(); ++i)
    scale += s.world().bodies.mass[i] * norm(s.world().bodies.velocity[i]);
  GasRun r;
  double contact_steps = 0.0;
  for (int k = 1; k <= steps; ++k) {
    s.step();
    contact_steps += static_cast<double>(s.contact_stats().contacts);
    if (k % 100 == 0) {
      const double err = (total() - e0) / e0;
      r.max_energy_error = std::max(r.max_energy_error, std::abs(err));
      r.final_energy_error = err;
      const Vec3 dp = momentum(s.world()) - p0;
      r.max_momentum_error = std::max(r.max_momentum_error, std::hypot(dp.x, dp.y) / scale);
    }
  }
  // A contact lasts ~t_c = 50 steps (more for lighter pairs' partners, less at grazing incidence).
  r.collisions = contact_steps / 50.0;
  return r;
}

TEST(ElasticFrictionlessGas, ConservesEnergyAndPeriodicMomentum) {
  const GasRun r = run_gas(20000);
  std::printf(
      "elastic gas, hidden-cap filter off: ~%.0f collisions, max |dE|/E = %.2e (final %+.2e), "
      "max |dp_xy| / sum m|v| = %.2e\n",
      r.collisions, r.max_energy_error, r.final_energy_error, r.max_momentum_error);
  EXPECT_GT(r.collisions, 2000.0);
  // Velocity Verlet at t_c/50 conserves a shadow energy: the true one fluctuates by O((pi/50)^2) of the
  // energy stored in contacts, without drift.
  EXPECT_LT(r.max_energy_error, 1.0e-3);
  EXPECT_LT(r.max_momentum_error, 1.0e-12);
}

}  // namespace
}  // namespace sheetflow
