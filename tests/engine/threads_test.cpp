// Shows what the OpenMP threads promise: a run repeats bit for bit with the same thread count, and one and
// two threads follow the same motion (they differ only by the round-off of summing contact forces in
// another order, which a short run keeps far below any physical scale).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "../testing/scene.hpp"
#include "sheetflow/engine/simulation.hpp"

namespace sheetflow {
namespace {

constexpr double r1 = 0.5e-3;  // m

struct ThreadedRun {
  Simulation sim;
  std::uint64_t most_contacts = 0;  // the largest contact count seen at the end of any 100 steps
};

ThreadedRun run_with_threads(int threads, int steps) {
  LinearSpringDashpotParams p;
  p.normal_stiffness = 8000.0;
  EngineOptions o{1.0e-6, 0.2 * 2.0 * r1, {}};
  o.threads = threads;
  ThreadedRun r{Simulation(testing::tumbling_grains(r1), ContactLaw{LinearSpringDashpot{p}}, o)};
  for (int done = 0; done < steps; done += 100) {
    r.sim.run_steps(100);
    r.most_contacts = std::max<std::uint64_t>(r.most_contacts, r.sim.contact_stats().contacts);
  }
  return r;
}

TEST(Threads, TwoThreadsTwiceGiveTheSameRunBitForBit) {
  const ThreadedRun ra = run_with_threads(2, 15000), rb = run_with_threads(2, 15000);
  const Simulation &a = ra.sim, &b = rb.sim;
  ASSERT_GT(ra.most_contacts, 1u) << "the grains collide";
  for (std::size_t i = 0; i < a.world().bodies.size(); ++i) {
    EXPECT_EQ(a.world().bodies.position[i], b.world().bodies.position[i]) << "body " << i;
    EXPECT_EQ(a.world().bodies.angular_momentum[i], b.world().bodies.angular_momentum[i]) << "body " << i;
  }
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
