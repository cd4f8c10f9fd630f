// Simulation::refresh_forces re-evaluates forces after an outside edit without advancing the contact history.
#include <gtest/gtest.h>

#include <cmath>

#include "../testing/scene.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

// A sphere on a floor under gravity tilted 10 deg (below atan mu), launched along the floor a moment ago:
// its contact sticks and the loaded tangential spring still oscillates (v_t != 0).
Simulation loaded_sphere(int steps) {
  World w = testing::empty_world({0.0, 0.0, 0.0}, {0.05, 0.05, 0.05},
                                 {9.81 * std::sin(0.1745), 0.0, -9.81 * std::cos(0.1745)});
  w.walls.push_back({{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  BodyInit b;
  b.position = {0.025, 0.025, 0.0025 - 1e-6};
  b.velocity = {0.002, 0.0, 0.0};
  add_body(w, CompositeShape::sphere(0.0025), 2650.0, b);
  LinearSpringDashpotParams p;
  p.normal_stiffness = 9000.0;
  p.friction = 0.5;
  Simulation s(std::move(w), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{2e-6, 5e-4, {}});
  s.run_steps(static_cast<std::uint64_t>(steps));
  return s;
}

TEST(Simulation, RefreshingForcesTwiceChangesNeitherForcesNorSprings) {
  Simulation s = loaded_sphere(0);  // sticking contact with v_t != 0: another v_t dt would show
  s.refresh_forces();
  const Vec3 f1 = s.world().bodies.force[0], t1 = s.world().bodies.torque[0];
  for (int k = 0; k < 5; ++k) s.refresh_forces();
  const Vec3 f2 = s.world().bodies.force[0], t2 = s.world().bodies.torque[0];
  EXPECT_GT(std::abs(f1.x), 0.0);
  EXPECT_NEAR(f2.x, f1.x, 1e-12 * norm(f1));
  EXPECT_NEAR(f2.z, f1.z, 1e-12 * norm(f1));
  EXPECT_NEAR(t2.y, t1.y, 1e-12 * std::max(1e-30, norm(t1)));
}

TEST(Simulation, ARefreshBetweenStepsLeavesTheTrajectoryUnchanged) {
  Simulation a = loaded_sphere(200);
  Simulation b = a;
  for (int k = 0; k < 100; ++k) b.refresh_forces();
  a.run_steps(5000);
  b.run_steps(5000);
  const double d = norm(a.world().bodies.position[0] - b.world().bodies.position[0]);
  EXPECT_LT(d, 1e-15);
}

}  // namespace
}  // namespace sheetflow
