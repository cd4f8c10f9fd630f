// Shows that the AVX-512 forms of the engine's vectorized loops (the contact law over a batch of contacts, the
// free turns of a batch of symmetric tops; parallel/wide_simd.hpp) give the bits of the build's own forms: the
// same run with them on and off ends in the same state, with either contact law, one or two threads, dry or
// under a wave, grains or spheres (whose contacts take the centred gather, pair_batch.hpp). Skipped where the
// processor has no AVX-512.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>

#include "../testing/scene.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/fluid/free_stream.hpp"
#include "sheetflow/parallel/wide_simd.hpp"

namespace sheetflow {
namespace {

constexpr double r1 = 0.5e-3;  // m

struct Setting {
  bool hertz;
  int threads;
  bool wet;
  double rolling_friction;
  testing::Crowd crowd = testing::Crowd::mixed;
};

std::string describe(const Setting& c) {
  return std::string(c.hertz ? "Hertz-Mindlin" : "linear") + ", " + std::to_string(c.threads) + " thread(s)" +
         (c.wet ? ", wet" : ", dry") + (c.rolling_friction > 0.0 ? ", rolling resistance" : "") +
         (c.crowd == testing::Crowd::spheres_only ? ", spheres" : "") +
         (c.crowd == testing::Crowd::grains_only ? ", grains only" : "");
}

struct WideRun {
  Simulation sim;
  std::uint64_t most_contacts = 0;  // the largest contact count at the end of any 100 steps
};

// 150 spheres and beach-sand grains (or only spheres, or only grains: runs of eight alike, which the integrator's
// AVX-512 form takes at once) crowded on a floor (testing::crowded_grains), 6000 steps, with the AVX-512 forms on
// or off.
WideRun run(const Setting& c, bool wide) {
  use_wide_simd(wide);
  ContactLaw law = LinearSpringDashpot{[&] {
    LinearSpringDashpotParams p;
    p.normal_stiffness = 8000.0;
    p.rolling_friction = c.rolling_friction;
    return p;
  }()};
  if (c.hertz) law = HertzMindlin{HertzMindlinParams{}};
  EngineOptions o{1.0e-6, 0.2 * 2.0 * r1, {}};
  o.threads = c.threads;
  std::optional<FluidCoupling> fluid;
  if (c.wet) fluid.emplace(FluidColumn(FluidColumnSettings{}), FreeStream::sine(2.0, 0.02), CouplingSettings{});
  WideRun r{Simulation(testing::crowded_grains(r1, 5, c.crowd), law, o, std::move(fluid))};
  for (int done = 0; done < 6000; done += 100) {
    r.sim.run_steps(100);
    r.most_contacts = std::max<std::uint64_t>(r.most_contacts, r.sim.contact_stats().contacts);
  }
  return r;
}

class WideSimd : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!wide_simd_supported()) GTEST_SKIP() << "this processor has no AVX-512: there is only one form";
    was_on_ = wide_simd_available();
  }
  void TearDown() override { use_wide_simd(was_on_); }
  bool was_on_ = false;
};

TEST_F(WideSimd, TheAvx512FormsOfTheStepGiveTheBitsOfTheBuildsOwn) {
  for (const Setting c : {Setting{false, 1, false, 0.0}, Setting{true, 1, false, 0.0}, Setting{false, 2, false, 0.0},
                          Setting{false, 1, true, 0.0}, Setting{false, 2, false, 0.1},
                          Setting{false, 1, false, 0.0, testing::Crowd::spheres_only},
                          Setting{false, 2, false, 0.1, testing::Crowd::spheres_only},
                          Setting{false, 1, false, 0.0, testing::Crowd::grains_only},
                          Setting{false, 2, true, 0.0, testing::Crowd::grains_only}}) {
    const WideRun ro = run(c, false), rw = run(c, true);
    const Simulation &own = ro.sim, &wide = rw.sim;
    const World &a = own.world(), &b = wide.world();
    const std::string what = describe(c);
    ASSERT_GT(ro.most_contacts, 50u) << "the grains touch, " << what;
    ASSERT_GT(own.neighbours().rebuild_count(), 1u) << "the list was rebuilt during the run, " << what;
    ASSERT_EQ(own.neighbours().centred_balls(), c.crowd == testing::Crowd::spheres_only) << what;
    EXPECT_EQ(own.contact_stats().contacts, wide.contact_stats().contacts) << what;
    EXPECT_EQ(own.contact_stats().hidden_dropped, wide.contact_stats().hidden_dropped) << what;
    EXPECT_EQ(own.contact_stats().force_from_fixed, wide.contact_stats().force_from_fixed) << what;
    for (std::size_t i = 0; i < a.bodies.size(); ++i) {
      EXPECT_EQ(a.bodies.position[i], b.bodies.position[i]) << "body " << i << ", " << what;
      EXPECT_EQ(a.bodies.orientation[i], b.bodies.orientation[i]) << "body " << i << ", " << what;
      EXPECT_EQ(a.bodies.velocity[i], b.bodies.velocity[i]) << "body " << i << ", " << what;
      EXPECT_EQ(a.bodies.angular_momentum[i], b.bodies.angular_momentum[i]) << "body " << i << ", " << what;
      EXPECT_EQ(a.bodies.angular_velocity[i], b.bodies.angular_velocity[i]) << "body " << i << ", " << what;
      EXPECT_EQ(a.bodies.force[i], b.bodies.force[i]) << "body " << i << ", " << what;
      EXPECT_EQ(a.bodies.axis[i], b.bodies.axis[i]) << "body " << i << ", " << what;
    }
    for (std::size_t k = 0; k < a.balls.size(); ++k)
      EXPECT_EQ(a.balls.position[k], b.balls.position[k]) << "ball " << k << ", " << what;
    const auto& sa = own.neighbours().springs();
    const auto& sb = wide.neighbours().springs();
    ASSERT_EQ(sa.size(), sb.size()) << what;
    for (std::size_t p = 0; p < sa.size(); ++p) EXPECT_EQ(sa[p], sb[p]) << "pair " << p << ", " << what;
    if (c.wet) {
      const auto ua = own.fluid()->column().velocity(), ub = wide.fluid()->column().velocity();
      for (std::size_t k = 0; k < ua.size(); ++k) EXPECT_EQ(ua[k], ub[k]) << "slab " << k << ", " << what;
    }
  }
}

TEST_F(WideSimd, TheSwitchTurnsTheFormsOnAndOff) {
  use_wide_simd(false);
  EXPECT_FALSE(wide_simd_available());
  use_wide_simd(true);
  EXPECT_TRUE(wide_simd_available());
}

}  // namespace
}  // namespace sheetflow
