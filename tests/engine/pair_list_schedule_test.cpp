// Shows that the Verlet skin sets only how often the pair list is rebuilt, never the motion: the list always
// holds every touching pair, in sorted order, so a bed run with a thin skin (many rebuilds) and with a thick
// one (few) follows the same trajectory bit for bit. This is what lets the skin be tuned for speed and a
// checkpoint be resumed with a fresh rebuild.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "../testing/scene.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double r1 = 0.5e-3;  // m

Simulation run_with_skin(double skin, int steps, std::uint64_t* most_contacts) {
  LinearSpringDashpotParams p;
  p.normal_stiffness = 8000.0;
  Simulation s(testing::tumbling_grains(r1), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{1.0e-6, skin, {}});
  for (int done = 0; done < steps; done += 100) {
    s.run_steps(100);
    *most_contacts = std::max<std::uint64_t>(*most_contacts, s.contact_stats().contacts);
  }
  return s;
}

TEST(PairListSchedule, ThinAndThickSkinsGiveTheSameTrajectoryBitForBit) {
  const int steps = 60000;  // 60 ms: the grains collide and land
  std::uint64_t thin_contacts = 0, thick_contacts = 0;
  const Simulation thin = run_with_skin(0.02 * 2.0 * r1, steps, &thin_contacts);
  const Simulation thick = run_with_skin(0.6 * 2.0 * r1, steps, &thick_contacts);
  // The test means something only if the two lists were rebuilt on different schedules.
  EXPECT_GT(thin.neighbours().rebuild_count(), 4 * thick.neighbours().rebuild_count());
  EXPECT_GT(thin_contacts, 1u) << "the grains collide";
  EXPECT_EQ(thin_contacts, thick_contacts);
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
