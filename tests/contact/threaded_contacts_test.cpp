// Shows that the threaded contact loop (pairs and balls cut into one part per thread, summed per body in
// thread order) gives the one-thread forces, torques and springs, for any team size, with rolling
// resistance, and with a scratch reused for another bed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "../testing/scene.hpp"
#include "sheetflow/contact/contact_forces.hpp"
#include "sheetflow/contact/laws/linear_spring_dashpot.hpp"
#include "sheetflow/contact/neighbour_list.hpp"
#include "sheetflow/parallel/body_split.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double r1 = 0.5e-3;  // m

World crowded_grains(std::uint64_t seed) { return testing::crowded_grains(r1, seed); }

struct Evaluated {
  World world;
  NeighbourList list;
  WallHistory walls;
  ContactStats stats;
};

// Forces of `world` with `threads` threads, after `calls` evaluations (springs building up between them).
Evaluated evaluate(const World& world, int threads, bool rolling, ContactScratch& scratch, int calls = 3,
                   const BodySplit* split = nullptr) {
  LinearSpringDashpotParams p;
  p.normal_stiffness = 8000.0;
  p.rolling_friction = rolling ? 0.1 : 0.0;
  const LinearSpringDashpot law(p);
  Evaluated e{world, {}, {}, {}};
  e.list.configure(e.world, 0.2 * r1, r1);
  if (rolling) e.list.keep_rolling_moments();
  e.list.rebuild(e.world);
  e.walls.resize(e.world.walls.size(), e.world.balls.size(), rolling);
  for (int c = 0; c < calls; ++c) {
    std::fill(e.world.bodies.force.begin(), e.world.bodies.force.end(), Vec3{});
    std::fill(e.world.bodies.torque.begin(), e.world.bodies.torque.end(), Vec3{});
    e.stats = rolling ? add_contact_forces<true>(e.world, e.list, e.walls, law, {}, 1e-6, &scratch, threads, split)
                      : add_contact_forces(e.world, e.list, e.walls, law, {}, 1e-6, &scratch, threads, split);
  }
  return e;
}

void expect_same_contacts(const Evaluated& one, const Evaluated& many, const char* what) {
  double scale_f = 0.0, scale_t = 0.0;
  for (std::size_t i = 0; i < one.world.bodies.size(); ++i) {
    scale_f = std::max(scale_f, norm(one.world.bodies.force[i]));
    scale_t = std::max(scale_t, norm(one.world.bodies.torque[i]));
  }
  ASSERT_GT(scale_f, 0.0);
  for (std::size_t i = 0; i < one.world.bodies.size(); ++i) {
    EXPECT_LT(norm(one.world.bodies.force[i] - many.world.bodies.force[i]), 1e-12 * scale_f) << what << ", body " << i;
    EXPECT_LT(norm(one.world.bodies.torque[i] - many.world.bodies.torque[i]), 1e-12 * scale_t) << what << ", body " << i;
  }
  EXPECT_EQ(one.list.springs(), many.list.springs()) << what << ": each pair's spring is computed the same way";
  EXPECT_EQ(one.list.rolling_moments(), many.list.rolling_moments()) << what;
  EXPECT_EQ(one.walls.spring, many.walls.spring) << what;
  EXPECT_EQ(one.stats.contacts, many.stats.contacts) << what;
  EXPECT_EQ(one.stats.wall_contacts, many.stats.wall_contacts) << what;
  EXPECT_EQ(one.stats.mobile_ends, many.stats.mobile_ends) << what;
  EXPECT_EQ(one.stats.max_overlap_ratio, many.stats.max_overlap_ratio) << what;
  EXPECT_LT(norm(one.stats.force_from_fixed - many.stats.force_from_fixed), 1e-12 * scale_f * 150) << what;
}

TEST(ThreadedContacts, TwoAndThreeThreadsGiveTheOneThreadForcesTorquesAndSprings) {
  for (const bool rolling : {false, true}) {
    const World w = crowded_grains(3);
    ContactScratch none, two, three;
    const Evaluated one = evaluate(w, 1, rolling, none);
    ASSERT_GT(one.stats.contacts, 200u) << "a crowded bed";
    ASSERT_GT(one.stats.wall_contacts, 5u);
    expect_same_contacts(one, evaluate(w, 2, rolling, two), rolling ? "2 threads, rolling" : "2 threads");
    expect_same_contacts(one, evaluate(w, 3, rolling, three), rolling ? "3 threads, rolling" : "3 threads");
  }
}

// With the step's body split each part zeroes and sums, of the other parts' bodies, only those its pairs touch
// (NeighbourList::cut_foreign_bodies). The bed is numbered at random, so each part's span covers nearly every
// body while its pairs reach a fraction of them: a body missing from a list would lose that part's forces.
TEST(ThreadedContacts, WithTheBodySplitEachPartSumsTheOtherPartsBodiesItTouchesAndNoMore) {
  const World w = crowded_grains(5);
  ContactScratch none;
  const Evaluated one = evaluate(w, 1, false, none);
  for (const int threads : {2, 3}) {
    BodySplit split;
    split.plan(w.bodies, static_cast<std::size_t>(threads));
    ContactScratch scratch;
    Evaluated many = evaluate(w, threads, false, scratch, 3, &split);
    expect_same_contacts(one, many, threads == 2 ? "2 threads, body split" : "3 threads, body split");
    const auto& foreign = many.list.cut_foreign_bodies();
    ASSERT_EQ(foreign.size(), static_cast<std::size_t>(threads)) << "listed for this team and split";
    // Each list is the brute-force set: the bodies of the part's pairs outside its own bodies.
    const std::vector<std::size_t>& cuts =
        many.list.balanced_cuts(many.world, static_cast<std::size_t>(threads), &split);
    for (std::size_t t = 0; t < foreign.size(); ++t) {
      const ThreadPart me{t, static_cast<std::size_t>(threads)};
      const std::size_t i0 = split.begin(me, w.bodies.size()), i1 = split.end(me, w.bodies.size());
      std::vector<std::uint32_t> expected;
      for (std::size_t p = cuts[t]; p < cuts[t + 1]; ++p)
        for (const std::uint32_t ball : {many.list.first()[p], many.list.second()[p]}) {
          const std::uint32_t body = many.world.balls.body[ball];
          if (body < i0 || body >= i1) expected.push_back(body);
        }
      std::sort(expected.begin(), expected.end());
      expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
      EXPECT_EQ(foreign[t], expected) << threads << " threads, part " << t;
      const auto span = many.list.cut_body_spans()[t];
      const std::size_t others_in_span =
          (span.second - span.first) - (std::min(i1, span.second) - std::min(std::max(i0, span.first), i1));
      EXPECT_LT(foreign[t].size(), others_in_span) << "fewer bodies summed than the span holds";
    }
  }
}

TEST(ThreadedContacts, AScratchReusedForAnotherBedKeepsNothingOfTheFirst) {
  ContactScratch reused;
  const Evaluated first = evaluate(crowded_grains(3), 3, false, reused);
  // Another bed with the same scratch, on fewer threads.
  const World other = crowded_grains(4);
  ContactScratch none;
  const Evaluated one = evaluate(other, 1, false, none);
  const Evaluated two = evaluate(other, 2, false, reused);
  expect_same_contacts(one, two, "a second bed, the scratch of the first");
  EXPECT_NE(first.list.first(), two.list.first()) << "the two beds have other pairs";
}

}  // namespace
}  // namespace sheetflow
