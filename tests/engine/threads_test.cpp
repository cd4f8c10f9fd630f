// Shows what the OpenMP threads promise: a run repeats bit for bit with the same thread count, and one and
// two threads follow the same motion (they differ only by the round-off of summing contact forces in
// another order, which a short run keeps far below any physical scale).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <optional>
#include <string>

#include "../testing/scene.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/fluid/free_stream.hpp"
#include "sheetflow/world/solid_volume_flux.hpp"

namespace sheetflow {
namespace {

constexpr double r1 = 0.5e-3;  // m

struct ThreadedRun {
  Simulation sim;
  std::uint64_t most_contacts = 0;  // the largest contact count seen at the end of any 100 steps
};

// wet: the grains in a 20-slab column of water under a strong wave (the fluid exchange is threaded too).
// one_region: the step in one parallel region (the default) or one region per pass; rolling_friction: the
// linear law's rolling resistance; crowded: 150 overlapping grains (testing::crowded_grains) instead of 60
// tumbling ones.
ThreadedRun run_with_threads(int threads, int steps, bool wet = false,
                             FluidVelocityAtGrain rule = FluidVelocityAtGrain::cm_slab, bool one_region = true,
                             double rolling_friction = 0.0, bool crowded = false) {
  LinearSpringDashpotParams p;
  p.normal_stiffness = 8000.0;
  p.rolling_friction = rolling_friction;
  EngineOptions o{1.0e-6, 0.2 * 2.0 * r1, {}};
  o.threads = threads;
  o.one_region_per_step = one_region;
  std::optional<FluidCoupling> fluid;
  if (wet) {
    FluidColumnSettings column;
    column.slabs = 20;
    CouplingSettings coupling;
    coupling.velocity_at_grain = rule;
    fluid.emplace(FluidColumn(column), FreeStream::sine(2.0, 0.02), coupling);
  }
  ThreadedRun r{Simulation(crowded ? testing::crowded_grains(r1, 3) : testing::tumbling_grains(r1), ContactLaw{LinearSpringDashpot{p}}, o, std::move(fluid))};
  for (int done = 0; done < steps; done += 100) {
    r.sim.run_steps(100);
    r.most_contacts = std::max<std::uint64_t>(r.most_contacts, r.sim.contact_stats().contacts);
  }
  return r;
}

TEST(Threads, TwoThreadsTwiceGiveTheSameRunBitForBit) {
  for (const bool wet : {false, true}) {
    const ThreadedRun ra = run_with_threads(2, 15000, wet), rb = run_with_threads(2, 15000, wet);
    const Simulation &a = ra.sim, &b = rb.sim;
    ASSERT_GT(ra.most_contacts, 1u) << "the grains collide";
    for (std::size_t i = 0; i < a.world().bodies.size(); ++i) {
      EXPECT_EQ(a.world().bodies.position[i], b.world().bodies.position[i]) << "body " << i << (wet ? ", wet" : "");
      EXPECT_EQ(a.world().bodies.angular_momentum[i], b.world().bodies.angular_momentum[i]) << "body " << i;
    }
    if (wet) {
      const auto ua = a.fluid()->column().velocity(), ub = b.fluid()->column().velocity();
      for (std::size_t k = 0; k < ua.size(); ++k) EXPECT_EQ(ua[k], ub[k]) << "slab " << k;
    }
  }
}

// One region per step changes only where the threads wait: the same passes, cuts and sums as a region per
// pass, so the same bits — through neighbour-list rebuilds (on one thread inside the region), the fluid's
// implicit step, both coupling rules and rolling resistance.
TEST(Threads, TheStepInOneParallelRegionGivesTheStepOfARegionPerPassBitForBit) {
  struct Setting {
    bool wet;
    FluidVelocityAtGrain rule;
    double rolling_friction;
    bool crowded;
  };
  for (const Setting c : {Setting{false, FluidVelocityAtGrain::cm_slab, 0.0, true},
                          Setting{false, FluidVelocityAtGrain::cm_slab, 0.1, true},
                          Setting{true, FluidVelocityAtGrain::cm_slab, 0.0, false},
                          Setting{true, FluidVelocityAtGrain::interpolated, 0.0, false}}) {
    const ThreadedRun one = run_with_threads(2, 8000, c.wet, c.rule, true, c.rolling_friction, c.crowded);
    const ThreadedRun per_pass = run_with_threads(2, 8000, c.wet, c.rule, false, c.rolling_friction, c.crowded);
    const Simulation &a = one.sim, &b = per_pass.sim;
    const std::string what = std::string(c.crowded ? "crowded, " : "") + (c.wet ? "wet" : "dry") + (c.rolling_friction > 0.0 ? ", rolling" : "") +
                             (c.rule == FluidVelocityAtGrain::interpolated ? ", interpolated" : "");
    ASSERT_GT(one.most_contacts, 1u) << "the grains collide, " << what;
    ASSERT_GT(a.neighbours().rebuild_count(), 2u) << "the list was rebuilt during the run, " << what;
    EXPECT_EQ(a.neighbours().rebuild_count(), b.neighbours().rebuild_count()) << what;
    EXPECT_EQ(a.contact_stats().contacts, b.contact_stats().contacts) << what;
    EXPECT_EQ(a.contact_stats().force_from_fixed, b.contact_stats().force_from_fixed) << what;
    EXPECT_EQ(a.world().step, b.world().step);
    EXPECT_EQ(a.world().time, b.world().time);
    for (std::size_t i = 0; i < a.world().bodies.size(); ++i) {
      EXPECT_EQ(a.world().bodies.position[i], b.world().bodies.position[i]) << "body " << i << ", " << what;
      EXPECT_EQ(a.world().bodies.velocity[i], b.world().bodies.velocity[i]) << "body " << i << ", " << what;
      EXPECT_EQ(a.world().bodies.angular_momentum[i], b.world().bodies.angular_momentum[i]) << "body " << i;
      EXPECT_EQ(a.world().bodies.angular_velocity[i], b.world().bodies.angular_velocity[i]) << "body " << i;
      EXPECT_EQ(a.world().bodies.force[i], b.world().bodies.force[i]) << "body " << i << ", " << what;
    }
    if (c.wet) {
      const auto ua = a.fluid()->column().velocity(), ub = b.fluid()->column().velocity();
      for (std::size_t k = 0; k < ua.size(); ++k) EXPECT_EQ(ua[k], ub[k]) << "slab " << k << ", " << what;
      EXPECT_EQ(a.fluid()->force_on_fixed_bodies_N(), b.fluid()->force_on_fixed_bodies_N()) << what;
    }
  }
}

// The grains' solid volume flux (the sheet-flow transport rate times the plan area), kept by the step: each thread
// sums its own bodies inside the step and the parts are added in thread order. It must be the sum over the state
// the step ends in, whatever the thread count and the form of the step.
TEST(Threads, TheSolidVolumeFluxKeptByTheStepIsTheSumOverTheGrainsItEndsWith) {
  for (const int threads : {1, 2, 3})
    for (const bool one_region : {true, false}) {
      ThreadedRun r = run_with_threads(threads, 0, /*wet=*/true, FluidVelocityAtGrain::cm_slab, one_region);
      r.sim.keep_solid_volume_flux();
      const Bodies& b = r.sim.world().bodies;
      double largest = 0.0;
      for (int block = 0; block < 30; ++block) {
        r.sim.run_steps(1 + block % 7);
        const Vec3 kept = r.sim.solid_volume_flux(), state = solid_volume_flux(b, 0, b.size());
        largest = std::max(largest, norm(state));
        if (threads == 1)
          EXPECT_EQ(kept, state) << "one thread adds the bodies in index order, step " << r.sim.world().step;
        else
          EXPECT_LT(norm(kept - state), 1e-12 * norm(state) + 1e-30)
              << threads << " threads, " << (one_region ? "one region" : "a region per pass") << ", step "
              << r.sim.world().step;
      }
      EXPECT_GT(largest, 0.0) << "the grains move";
    }
}

void expect_one_and_two_threads_alike_under_a_wave(FluidVelocityAtGrain rule, int steps = 15000) {
  const ThreadedRun one = run_with_threads(1, steps, true, rule), two = run_with_threads(2, steps, true, rule);
  double worst = 0.0;
  for (std::size_t i = 0; i < one.sim.world().bodies.size(); ++i)
    worst = std::max(worst, norm(one.sim.world().bodies.position[i] - two.sim.world().bodies.position[i]));
  EXPECT_LT(worst, 1e-6 * r1) << "largest position difference, m";
  const auto u1 = one.sim.fluid()->column().velocity(), u2 = two.sim.fluid()->column().velocity();
  double moved = 0.0;
  for (std::size_t k = 0; k < u1.size(); ++k) {
    EXPECT_NEAR(u1[k], u2[k], 1e-9) << "slab " << k << " (m/s)";
    moved = std::max(moved, std::abs(u1[k]));
  }
  EXPECT_GT(moved, 0.1) << "the wave moved the water";
  double du = 0.0;
  for (std::size_t k = 0; k < u1.size(); ++k) du = std::max(du, std::abs(u1[k] - u2[k]));
  std::cout << "after " << steps << " steps: grains " << worst << " m apart, water " << du << " m/s\n";
  EXPECT_NEAR(one.sim.fluid()->force_on_fixed_bodies_N(), two.sim.fluid()->force_on_fixed_bodies_N(), 1e-12);
}

TEST(Threads, OneAndTwoThreadsMoveGrainsAndWaterAlikeUnderAWave) {
  expect_one_and_two_threads_alike_under_a_wave(FluidVelocityAtGrain::cm_slab);
}

TEST(Threads, OneAndTwoThreadsAlsoAgreeWithTheFluidVelocityInterpolatedAtTheGrains) {
  // The two thread counts differ by round-off that the colliding grains amplify: 2e-15 m after 5 000 steps,
  // 2e-12 m after 10 000, 7e-10 m after 15 000 in this bed (the CM rule's: 8e-13 m after 15 000), so the
  // comparison is made after 10 000 steps, where either is still round-off.
  expect_one_and_two_threads_alike_under_a_wave(FluidVelocityAtGrain::interpolated, 10000);
  const ThreadedRun a = run_with_threads(2, 3000, true, FluidVelocityAtGrain::interpolated);
  const ThreadedRun b = run_with_threads(2, 3000, true, FluidVelocityAtGrain::interpolated);
  for (std::size_t i = 0; i < a.sim.world().bodies.size(); ++i)
    EXPECT_EQ(a.sim.world().bodies.position[i], b.sim.world().bodies.position[i]) << "two threads twice, body " << i;
}

TEST(Threads, OneAndTwoThreadsFollowTheSameMotion) {
  // 15 ms: the grains collide with one another, but round-off has not yet grown.
  const ThreadedRun r1run = run_with_threads(1, 15000), r2run = run_with_threads(2, 15000);
  const Simulation &one = r1run.sim, &two = r2run.sim;
  ASSERT_GT(r1run.most_contacts, 1u) << "the grains collide";
  EXPECT_EQ(r1run.most_contacts, r2run.most_contacts);
  double worst = 0.0;
  for (std::size_t i = 0; i < one.world().bodies.size(); ++i)
    worst = std::max(worst, norm(one.world().bodies.position[i] - two.world().bodies.position[i]));
  EXPECT_LT(worst, 1e-6 * r1) << "largest position difference, m (measured 1.7e-12 m: round-off grown by the collisions)";
  const Energies e1 = one.energies(), e2 = two.energies();
  EXPECT_NEAR(e1.total(), e2.total(), 1e-9 * std::abs(e1.total()));
}

}  // namespace
}  // namespace sheetflow
