// Shows that the tangential spring of a ball pair belongs to the pair (SPEC §3): a sphere held in a pocket of
// fixed balls under tilted gravity, sitting on the periodic corner and crossing the x face, feels the same
// force whether the neighbour list is rebuilt every step or never.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <utility>

#include "../testing/scene.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double R = 2.5e-3;  // m
constexpr double rho = 2650.0;

// Four fixed balls around the (x, y) = (0, 0) corner of a 20 mm periodic square, each across a periodic face
// from the others, and a mobile sphere resting on all four, 10 nm on the +x side of the x face. Gravity,
// tilted 15 deg towards -x, pushes it across the face and loads the four tangential springs.
World pocket_world() {
  const double lx = 8.0 * R, a = 0.8 * R;
  const double tilt = 15.0 * pi / 180.0;
  World w =
      testing::empty_world({0.0, 0.0, 0.0}, {lx, lx, 10.0 * R}, {-9.81 * std::sin(tilt), 0.0, -9.81 * std::cos(tilt)});
  BodyInit fixed;
  fixed.frozen = true;
  for (const double x : {a, lx - a}) {
    for (const double y : {a, lx - a}) {
      fixed.position = {x, y, R};
      add_body(w, CompositeShape::sphere(R), rho, fixed);
    }
  }
  BodyInit s;
  s.position = {1.0e-8, 0.0, R + std::sqrt(4.0 * R * R - 2.0 * a * a)};
  add_body(w, CompositeShape::sphere(R), rho, s);
  return w;
}

LinearSpringDashpotParams params() {
  LinearSpringDashpotParams p;
  p.normal_stiffness = 9.0e3;
  p.restitution = 0.8;
  p.friction = 0.5;
  return p;
}

Simulation pocket_simulation(double skin, double dt) {
  return Simulation(pocket_world(), ContactLaw{LinearSpringDashpot{params()}}, EngineOptions{dt, skin, {}});
}

std::map<std::pair<std::uint32_t, std::uint32_t>, Vec3> active_springs(const NeighbourList& list) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, Vec3> m;
  for (std::size_t p = 0; p < list.size(); ++p) {
    if (list.springs()[p] != Vec3{}) m[{list.first()[p], list.second()[p]}] = list.springs()[p];
  }
  return m;
}

TEST(SpringHistory, SurvivesNeighbourListRebuildsAndPeriodicWrapping) {
  const double mass = CompositeShape::sphere(R).mass(rho);
  const double dt = 0.02 * std::numbers::pi * std::sqrt(mass / params().normal_stiffness);  // t_c / 50
  // A: skin 1e-12 m, rebuilt whenever the sphere creeps by half a picometre, i.e. nearly every step.
  // B: skin R/2, never rebuilt after the first build.
  Simulation a = pocket_simulation(1.0e-12, dt);
  Simulation b = pocket_simulation(0.5 * R, dt);
  const std::size_t s = 4;  // the mobile sphere
  const double kt = LinearSpringDashpot(params()).tangential_stiffness();
  const double lx = a.world().box.length_x();
  double max_spring_force = 0.0;
  bool crossed = false;
  for (int k = 0; k < 3000; ++k) {
    a.step();
    b.step();
    const auto& ba = a.world().bodies;
    const auto& bb = b.world().bodies;
    ASSERT_EQ(ba.position[s], bb.position[s]) << "step " << k;
    ASSERT_EQ(ba.velocity[s], bb.velocity[s]) << "step " << k;
    ASSERT_EQ(ba.angular_momentum[s], bb.angular_momentum[s]) << "step " << k;
    ASSERT_EQ(ba.force[s], bb.force[s]) << "step " << k;
    const auto springs_a = active_springs(a.neighbours());
    ASSERT_EQ(springs_a, active_springs(b.neighbours())) << "step " << k;
    for (const auto& [pair, xi] : springs_a) max_spring_force = std::max(max_spring_force, kt * norm(xi));
    crossed = crossed || ba.position[s].x > 0.5 * lx;
  }
  const auto& final_state = a.world().bodies;
  std::printf(
      "pocket: %llu rebuilds (A) vs %llu (B); sphere at x = L - %.3e m; largest spring force %.3f m g; "
      "speed %.1e m/s\n",
      static_cast<unsigned long long>(a.neighbours().rebuild_count()),
      static_cast<unsigned long long>(b.neighbours().rebuild_count()), lx - final_state.position[s].x,
      max_spring_force / (mass * 9.81), norm(final_state.velocity[s]));
  EXPECT_GT(a.neighbours().rebuild_count(), 1000u);
  EXPECT_EQ(b.neighbours().rebuild_count(), 1u);
  EXPECT_TRUE(crossed) << "the sphere never crossed the periodic x face";
  EXPECT_EQ(a.contact_stats().contacts, 4u);
  // The springs carry a real share of the load, so losing one would change the force.
  EXPECT_GT(max_spring_force, 0.02 * mass * 9.81);

  // The same state without its history (a fresh Simulation starts every spring at zero) feels a different
  // force: the comparison above could fail.
  Simulation fresh(a.world(), ContactLaw{LinearSpringDashpot{params()}}, EngineOptions{dt, 0.5 * R, {}});
  const double history_share = norm(fresh.world().bodies.force[s] - final_state.force[s]);
  std::printf("force change when the history is dropped: %.3f m g\n", history_share / (mass * 9.81));
  EXPECT_GT(history_share, 0.02 * mass * 9.81);
}

}  // namespace
}  // namespace sheetflow
