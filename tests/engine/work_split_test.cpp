// Shows how the threads' work is cut: bodies by mobile count (fixed bodies cost the integrator nothing) and
// pairs by expected contact work (a touching pair costs ~10 rejected ones, and a part's wall contacts count as
// its work), each a plain function of the
// state, so a run repeats bit for bit and a restored checkpoint cuts the same way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <vector>

#include "../testing/scene.hpp"
#include "sheetflow/contact/neighbour_list.hpp"
#include "sheetflow/parallel/body_split.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double r = 0.5e-3;  // m

// A row of `fixed` fixed spheres, then `mobile` mobile ones, along x: a bed numbered bottom-up.
World fixed_then_mobile(int fixed, int mobile, double gap) {
  const double pitch = 2.0 * r + gap;
  World w = testing::empty_world({0.0, 0.0, 0.0}, {pitch * (fixed + mobile), 8.0 * r, 8.0 * r});
  for (int k = 0; k < fixed + mobile; ++k) {
    BodyInit init;
    init.position = {pitch * (k + 0.5), 4.0 * r, 4.0 * r};
    init.frozen = k < fixed;
    add_body(w, CompositeShape::sphere(r), 2650.0, init);
  }
  update_derived_state(w);
  return w;
}

std::size_t mobile_in(const Bodies& b, std::size_t begin, std::size_t end) {
  std::size_t m = 0;
  for (std::size_t i = begin; i < end; ++i) m += !b.frozen(i);
  return m;
}

TEST(WorkSplit, EachThreadIntegratesAsManyMobileBodiesWhenTheFixedOnesComeFirst) {
  const World w = fixed_then_mobile(40, 60, 0.1 * r);
  BodySplit split;
  split.plan(w.bodies, 2);
  const std::size_t n = w.bodies.size();
  const ThreadPart first{0, 2}, second{1, 2};
  EXPECT_EQ(split.begin(first, n), 0u);
  EXPECT_EQ(split.end(first, n), split.begin(second, n));
  EXPECT_EQ(split.end(second, n), n);
  EXPECT_EQ(mobile_in(w.bodies, 0, split.end(first, n)), 30u);
  EXPECT_EQ(mobile_in(w.bodies, split.begin(second, n), n), 30u);
  // An even cut by count would give the first thread 10 mobile bodies and the second 50.
  EXPECT_EQ(mobile_in(w.bodies, first.begin(n), first.end(n)), 10u);
  // A team of another size than planned is cut evenly, not out of range.
  const ThreadPart of_three{2, 3};
  EXPECT_EQ(split.begin(of_three, n), of_three.begin(n));
  EXPECT_EQ(split.end(of_three, n), n);
}

TEST(WorkSplit, EachThreadChecksAndLoadsTheBallsOfItsOwnBodies) {
  // Fixed spheres, then composites (two balls each): each part's balls are exactly its bodies' balls, so the
  // per-ball passes of the step touch the state its thread integrates.
  World w = fixed_then_mobile(10, 0, 0.1 * r);
  w.box.hi = {40.0 * r, 40.0 * r, 40.0 * r};
  for (int k = 0; k < 20; ++k) {
    BodyInit init;
    init.position = {(2.0 * k + 1.0) * r, 20.0 * r, 20.0 * r};
    add_body(w, testing::beach_sand(r), 2650.0, init);
  }
  BodySplit split;
  split.plan(w.bodies, 2);
  const std::size_t n = w.bodies.size(), nb = w.balls.size();
  ASSERT_EQ(nb, 10u + 2u * 20u);
  for (const ThreadPart me : {ThreadPart{0, 2}, ThreadPart{1, 2}}) {
    const std::size_t b0 = split.begin(me, n), b1 = split.end(me, n);
    std::size_t expected_begin = nb, expected_end = 0;
    for (std::size_t i = b0; i < b1; ++i) {
      expected_begin = std::min<std::size_t>(expected_begin, w.bodies.first_ball[i]);
      expected_end = std::max<std::size_t>(expected_end, w.bodies.first_ball[i] + w.bodies.ball_count[i]);
    }
    EXPECT_EQ(split.ball_begin(me, nb), expected_begin);
    EXPECT_EQ(split.ball_end(me, nb), expected_end);
  }
  EXPECT_EQ(split.ball_begin(ThreadPart{0, 2}, nb), 0u);
  EXPECT_EQ(split.ball_end(ThreadPart{1, 2}, nb), nb);
  // Fixed spheres first: the first part holds 10 + 10 bodies, 10 + 20 balls.
  EXPECT_EQ(split.ball_end(ThreadPart{0, 2}, nb), 30u);
  // Another team or ball count: an even cut, in range.
  EXPECT_EQ(split.ball_end(ThreadPart{2, 3}, nb), nb);
  EXPECT_EQ(split.ball_end(ThreadPart{0, 2}, nb + 1), (nb + 1) / 2);
}

TEST(WorkSplit, PairsAreCutSoThatTouchingPairsWeighTenTimesTheOthers) {
  // 50 touching neighbours (overlap 0.05 r), then 50 spaced 0.2 r apart, inside the skin: 50 touching pairs
  // of weight 10 (the last bridges the two groups), 50 apart pairs of weight 1 (one closes the periodic row
  // and is listed second, as ball 0's pair with ball 99).
  World w = fixed_then_mobile(0, 50, -0.05 * r);
  const double pitch_apart = 2.0 * r + 0.2 * r;
  const double x0 = w.box.hi.x;
  w.box.hi.x = x0 + 50 * pitch_apart;
  for (int k = 0; k < 50; ++k) {
    BodyInit init;
    init.position = {x0 + pitch_apart * (k + 0.5) - 0.1 * r, 4.0 * r, 4.0 * r};
    add_body(w, CompositeShape::sphere(r), 2650.0, init);
  }
  update_derived_state(w);
  NeighbourList list;
  list.configure(w, 0.4 * r, r);
  list.rebuild(w);
  ASSERT_EQ(list.size(), 100u);  // 99 neighbours along the row and the periodic pair closing it
  const std::vector<std::size_t>& cuts = list.balanced_cuts(w, 2);
  ASSERT_EQ(cuts.size(), 3u);
  EXPECT_EQ(cuts.front(), 0u);
  EXPECT_EQ(cuts.back(), list.size());
  // Total work 50 * 10 + 50 = 550; the prefix after pair k >= 1 is 10 k + 1, so half of it, 275, is
  // reached at pair 28 and the first part is [0, 29) (an even cut by count, [0, 50), would give the first
  // thread 491 of the 550).
  EXPECT_EQ(cuts[1], 29u);
  // Cached until the list is rebuilt; asking for another team size plans again.
  EXPECT_EQ(&list.balanced_cuts(w, 2), &cuts);
  EXPECT_EQ(list.balanced_cuts(w, 4).size(), 5u);
}

TEST(WorkSplit, EachPartsWallContactsCountInTheCutOfThePairs) {
  // Two touching rows of 50 spheres along x (overlap 0.05 r): the first (bodies 0-49) resting on a floor, the
  // second (50-99) high above it. The body split gives the first part the floor row, whose 50 wall contacts it
  // computes besides its pairs: 100 touching pairs of weight 10 (each row closed periodically) and 50 wall
  // contacts of weight 10 make 1 500, so the first part takes 25 pairs with its 500 of wall work, not 50.
  const double pitch = 1.95 * r;
  World w = testing::empty_world({0.0, 0.0, 0.0}, {50 * pitch, 8.0 * r, 16.0 * r});
  w.walls.push_back(Wall{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  for (const double z : {0.95 * r, 10.0 * r})
    for (int k = 0; k < 50; ++k) {
      BodyInit init;
      init.position = {pitch * (k + 0.5), 4.0 * r, z};
      add_body(w, CompositeShape::sphere(r), 2650.0, init);
    }
  update_derived_state(w);
  NeighbourList list;
  list.configure(w, 0.4 * r, r);
  list.rebuild(w);
  ASSERT_EQ(list.size(), 100u);
  ASSERT_EQ(list.wall_candidates(0).size(), 50u) << "the floor row";
  BodySplit split;
  split.plan(w.bodies, 2);
  ASSERT_EQ(split.end(ThreadPart{0, 2}, w.bodies.size()), 50u);
  EXPECT_EQ(list.balanced_cuts(w, 2, &split)[1], 25u);
  // Without the split the wall work is not assigned to a part: the pairs alone are cut evenly.
  EXPECT_EQ(list.balanced_cuts(w, 2)[1], 50u);
  // And with it again (the cut follows the split it is asked for).
  EXPECT_EQ(list.balanced_cuts(w, 2, &split)[1], 25u);
}

}  // namespace
}  // namespace sheetflow
