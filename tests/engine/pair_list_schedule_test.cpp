// Shows that the Verlet skin sets only how often the pair list is rebuilt, never the motion: the list always
// holds every touching pair, in sorted order, so a bed run with a thin skin (many rebuilds) and with a thick
// one (few) follows the same trajectory bit for bit. This is what lets the skin be tuned for speed and a
// checkpoint be resumed with a fresh rebuild.
#include <gtest/gtest.h>

#include <random>

#include "../testing/scene.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double r1 = 0.5e-3;  // m

// 60 beach-sand grains and spheres thrown at one another above a floor, periodic in x and y.
World tumbling_grains() {
  World w = testing::empty_world({0.0, 0.0, 0.0}, {8.0e-3, 6.0e-3, 0.02}, {0.0, 0.0, -9.81});
  w.walls.push_back(Wall{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int k = 0;
  for (int iz = 0; iz < 5; ++iz)
    for (int iy = 0; iy < 3; ++iy)
      for (int ix = 0; ix < 4; ++ix, ++k) {
        BodyInit init;
        init.position = {(ix + 0.5) * 2.0e-3, (iy + 0.5) * 2.0e-3, (iz + 0.6) * 1.9e-3};
        init.orientation = testing::random_orientation(rng);
        init.velocity = {0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)};  // m/s
        init.angular_velocity = {200.0 * u(rng), 200.0 * u(rng), 200.0 * u(rng)};  // rad/s
        add_body(w, k % 3 == 0 ? CompositeShape::sphere(0.8 * r1) : testing::beach_sand(r1), 2650.0, init);
      }
  return w;
}

Simulation run_with_skin(double skin, int steps) {
  LinearSpringDashpotParams p;
  p.normal_stiffness = 8000.0;
  Simulation s(tumbling_grains(), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{1.0e-6, skin, {}});
  s.run_steps(steps);
  return s;
}

TEST(PairListSchedule, ThinAndThickSkinsGiveTheSameTrajectoryBitForBit) {
  const int steps = 60000;  // 60 ms: the grains collide and land
  const Simulation thin = run_with_skin(0.02 * 2.0 * r1, steps);
  const Simulation thick = run_with_skin(0.6 * 2.0 * r1, steps);
  // The test means something only if the two lists were rebuilt on different schedules.
  EXPECT_GT(thin.neighbours().rebuild_count(), 4 * thick.neighbours().rebuild_count());
  EXPECT_GT(thin.contact_stats().contacts, 0u) << "the grains touch at the end";
  const auto& a = thin.world().bodies;
  const auto& b = thick.world().bodies;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position[i], b.position[i]) << "body " << i;
    EXPECT_EQ(a.velocity[i], b.velocity[i]) << "body " << i;
    EXPECT_EQ(a.orientation[i], b.orientation[i]) << "body " << i;
    EXPECT_EQ(a.angular_momentum[i], b.angular_momentum[i]) << "body " << i;
  }
}

}  // namespace
}  // namespace sheetflow
