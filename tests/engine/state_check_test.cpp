// Run-time guards: a state going wrong is caught at the next output time, with the body, the step and a
// likely cause, before it wastes hours.
#include <gtest/gtest.h>

#include <limits>

#include "../testing/scene.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/engine/state_check.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

// Two spheres of 1 mm on a floor, `gap` apart (negative: overlapping), with soft or stiff contacts.
Simulation pair(double gap_m, double stiffness_N_per_m, const Vec3& velocity = {}) {
  World w = testing::empty_world({0.0, 0.0, 0.0}, {0.01, 0.01, 0.01}, {0.0, 0.0, -9.81});
  w.walls.push_back({{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  for (int k = 0; k < 2; ++k) {
    BodyInit b;
    b.position = {0.004 + k * (0.001 + gap_m), 0.005, 0.0005};
    b.velocity = velocity;
    add_body(w, CompositeShape::sphere(0.0005), 2650.0, b);
  }
  LinearSpringDashpotParams p;
  p.normal_stiffness = stiffness_N_per_m;
  Simulation s(std::move(w), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{1e-6, 1e-4, {}});
  s.refresh_forces();
  return s;
}

TEST(SoundState, TwoGrainsAtRestOnTheFloorAreSound) {
  EXPECT_FALSE(find_unsound_state(pair(1e-5, 1e4)).has_value());
}

TEST(SoundState, AnOverlapOfAQuarterDiameterStopsTheRunNamingTheStiffness) {
  const auto why = find_unsound_state(pair(-0.00025, 1e4));
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("overlaps by 0.25 of a diameter at step 0"), std::string::npos) << *why;
  EXPECT_NE(why->find("normal_stiffness_N_per_m"), std::string::npos) << *why;
}

TEST(SoundState, AGrainBelowTheFloorHasTunnelledThroughTheBase) {
  Simulation s = pair(1e-5, 1e4);
  s.world().bodies.position[1].z = -0.0002;
  const auto why = find_unsound_state(s);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("body 1 is below the floor"), std::string::npos) << *why;
}

TEST(SoundState, AGrainFasterThanTheLimitMeansTheEnergyIsBlowingUp) {
  Simulation s = pair(1e-5, 1e4);
  s.world().bodies.velocity[0] = {150.0, 0.0, 0.0};
  const auto why = find_unsound_state(s);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("body 0 moves at 150 m/s"), std::string::npos) << *why;
  EXPECT_FALSE(find_unsound_state(s, SoundStateLimits{0.2, 200.0}).has_value()) << "the limit is the caller's";
}

TEST(SoundState, ANonFiniteStateIsNamedFirst) {
  Simulation s = pair(-0.00025, 1e4);
  s.world().bodies.velocity[1].y = std::numeric_limits<double>::quiet_NaN();
  const auto why = find_unsound_state(s);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("body 1 has a non-finite velocity"), std::string::npos) << *why;
}

TEST(SoundState, ANonFiniteFluidVelocityIsNamedWithItsSlab) {
  World w = testing::empty_world({0.0, 0.0, 0.0}, {0.01, 0.01, 0.01}, {0.0, 0.0, -9.81});
  FluidColumnSettings c;
  c.slabs = 10;
  FluidColumn column(c);
  column.velocity()[3] = std::numeric_limits<double>::infinity();
  Simulation s(std::move(w), ContactLaw{LinearSpringDashpot{LinearSpringDashpotParams{}}}, EngineOptions{1e-6, 1e-4, {}},
               FluidCoupling(std::move(column), FreeStream::sine(1.0, 1.0), CouplingSettings{}));
  const auto why = find_unsound_state(s);
  ASSERT_TRUE(why.has_value());
  EXPECT_EQ(why->rfind("slab 3 of the fluid column has a non-finite velocity at step 0 (t = 0 s): ", 0), 0u) << *why;
}

}  // namespace
}  // namespace sheetflow
