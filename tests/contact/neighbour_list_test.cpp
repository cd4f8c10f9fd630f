// Shows that the cell-list Verlet pair list is exactly the O(N^2) minimum-image search (SPEC §3, detection) on
// random periodic mixtures of spheres and composites, before and after moves with rebuilds, and that each
// surviving pair keeps its tangential spring through rebuilds and periodic wrapping.
#include "sheetflow/contact/neighbour_list.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "../testing/scene.hpp"
#include "sheetflow/parallel/thread_part.hpp"
#include "sheetflow/parallel/wide_simd.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

using testing::BallPair;
using testing::brute_force_pairs;

constexpr double pi = std::numbers::pi;
constexpr double r = 1.0e-3;  // m, the largest ball radius
constexpr double skin = 0.2 * r;

// 120 bodies in a 12 x 11 x 8 mm box (5 cells across in x and y): spheres of several sizes, beach-sand
// grains, overlapping and touching equal-ball dumbbells, a fifth frozen; some centres pinned to the periodic
// faces and corners, some balls outside the box in z. Overlaps are allowed: this tests geometry only.
World random_mixture(std::mt19937_64& rng) {
  World w = testing::empty_world({0.0, 0.0, 0.0}, {12.0 * r, 11.0 * r, 8.0 * r});
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const CompositeShape shapes[] = {
      CompositeShape::sphere(r), CompositeShape::sphere(0.5 * r),      CompositeShape::sphere(0.8 * r),
      testing::beach_sand(r),    CompositeShape(0.6 * r, 0.6 * r, pi), CompositeShape(0.9 * r, 0.45 * r, 0.4 * pi)};
  const double lx = w.box.length_x(), ly = w.box.length_y();
  const double edge[] = {0.0, 1.0e-3 * r, lx - 1.0e-3 * r, lx * (1.0 - 1e-12)};
  for (int k = 0; k < 120; ++k) {
    BodyInit init;
    init.position = {lx * u(rng), ly * u(rng), -0.5 * r + 9.0 * r * u(rng)};
    if (k < 8) init.position.x = edge[k % 4];                                      // on the x faces
    if (k >= 4 && k < 12) init.position.y = ly * (k % 2 == 0 ? 0.0 : 1.0 - 1e-9);  // y faces and corners
    init.orientation = testing::random_orientation(rng);
    init.frozen = u(rng) < 0.2;
    add_body(w, shapes[k % 6], 2650.0, init);
  }
  return w;
}

std::vector<BallPair> list_pairs(const NeighbourList& list) {
  std::vector<BallPair> pairs;
  for (std::size_t p = 0; p < list.size(); ++p) pairs.push_back({list.first()[p], list.second()[p]});
  return pairs;
}

// The list's own invariants: sorted, a < b, different bodies, not both frozen.
void expect_well_formed(const World& w, const NeighbourList& list) {
  const auto pairs = list_pairs(list);
  EXPECT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));
  EXPECT_EQ(std::adjacent_find(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& p : pairs) {
    EXPECT_LT(p.a, p.b);
    const auto ba = w.balls.body[p.a], bb = w.balls.body[p.b];
    EXPECT_NE(ba, bb) << "same-body pair " << p.a << "," << p.b;
    EXPECT_FALSE(w.bodies.frozen(ba) && w.bodies.frozen(bb)) << "frozen-frozen pair " << p.a << "," << p.b;
  }
}

void move_bodies(World& w, std::mt19937_64& rng, double max_step) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    if (w.bodies.frozen(i)) continue;
    w.bodies.position[i] = w.box.wrap(w.bodies.position[i] + max_step * Vec3{u(rng), u(rng), 0.3 * u(rng)});
    const Quat turn = axis_angle(testing::random_unit_vector(rng), 0.3 * u(rng) * max_step / r);
    w.bodies.orientation[i] = normalized(turn * w.bodies.orientation[i]);
  }
  update_derived_state(w);
}

// Runs a test body with the AVX-512 forms on or off (where the processor has them), then restores the switch.
class NeighbourListSearchForms : public ::testing::Test {
 protected:
  void TearDown() override { use_wide_simd(was_on_); }
  bool was_on_ = wide_simd_available();
};

TEST_F(NeighbourListSearchForms, EqualsTheBruteForceSearchOnRandomPeriodicMixtures) {
  std::size_t total_pairs = 0, boundary_pairs = 0;
  for (const unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 9u, 10u}) {
    // Odd seeds in the build's own search, even ones in the AVX-512 form where the processor has it.
    use_wide_simd(seed % 2 == 0);
    std::mt19937_64 rng(seed);
    const World w = random_mixture(rng);
    NeighbourList list;
    list.configure(w, skin, r);
    list.rebuild(w);
    const auto expected = brute_force_pairs(w, skin);
    EXPECT_EQ(list_pairs(list), expected) << "seed " << seed;
    expect_well_formed(w, list);
    // Searched by 2 and 3 threads (even cuts, and the cut of a body split): the same list.
    for (const int threads : {2, 3}) {
      NeighbourList threaded;
      threaded.configure(w, skin, r);
      threaded.rebuild(w, threads);
      EXPECT_EQ(list_pairs(threaded), expected) << "seed " << seed << ", " << threads << " threads";
      BodySplit split;
      split.plan(w.bodies, static_cast<std::size_t>(threads));
      threaded.rebuild(w, threads, &split);
      EXPECT_EQ(list_pairs(threaded), expected) << "seed " << seed << ", " << threads << " threads, body split";
      // And from inside a parallel region, each thread of the team searching its part (the step in one region).
      NeighbourList in_region;
      in_region.configure(w, skin, r);
#pragma omp parallel num_threads(threads)
      in_region.rebuild_part(w, this_thread_part(), &split);
      EXPECT_EQ(list_pairs(in_region), expected) << "seed " << seed << ", " << threads << " threads in a region";
    }
    total_pairs += expected.size();
    for (const auto& p : expected) {  // pairs that only exist through the minimum image
      if (norm(w.balls.position[p.b] - w.balls.position[p.a]) > w.balls.radius[p.a] + w.balls.radius[p.b] + skin)
        ++boundary_pairs;
    }
  }
  std::printf("brute force: %zu pairs over 10 configurations, %zu of them across a periodic face\n", total_pairs,
              boundary_pairs);
  EXPECT_GT(total_pairs, 1000u);
  EXPECT_GT(boundary_pairs, 100u);
}

TEST_F(NeighbourListSearchForms, TheWideSearchListsTheSamePairs) {
  if (!wide_simd_supported()) GTEST_SKIP() << "no AVX-512 here: the build's search is the only one";
  // Pairs of balls whose surfaces are the skin apart to within a few units in the last place, in every direction
  // and across the periodic faces (some of them fixed): where a search rounding otherwise would decide otherwise.
  World w = testing::empty_world({0.0, 0.0, 0.0}, {12.0 * r, 12.0 * r, 40.0 * r});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 400; ++k) {
    BodyInit a, b;
    a.position = {12.0 * r * u(rng), 12.0 * r * u(rng), 4.0 * r + 32.0 * r * u(rng)};
    const double phi = 2.0 * pi * u(rng), c = 2.0 * u(rng) - 1.0, s = std::sqrt(1.0 - c * c);
    const double rb = k % 2 == 0 ? r : 0.7 * r, cut = r + rb + skin;
    const double apart = cut * (1.0 + 1e-16 * static_cast<double>(k % 9 - 4));
    b.position = w.box.wrap(a.position + apart * Vec3{s * std::cos(phi), s * std::sin(phi), c});
    a.frozen = k % 7 == 0;
    b.frozen = k % 5 == 0;
    add_body(w, CompositeShape::sphere(r), 2650.0, a);
    add_body(w, CompositeShape::sphere(rb), 2650.0, b);
  }
  update_derived_state(w);
  std::vector<BallPair> found[2];
  for (const bool wide : {false, true}) {
    use_wide_simd(wide);
    NeighbourList list;
    list.configure(w, skin, r);
    list.rebuild(w);
    expect_well_formed(w, list);
    found[wide] = list_pairs(list);
  }
  std::size_t close = 0, listed_close = 0;
  for (std::size_t k = 0; k < w.balls.size(); k += 2) {
    const double cut = w.balls.radius[k] + w.balls.radius[k + 1] + skin;
    const double gap2 = norm2(w.box.minimum_image(w.balls.position[k + 1] - w.balls.position[k])) / (cut * cut);
    if (std::abs(gap2 - 1.0) < 1e-15 && !(w.bodies.frozen(k) && w.bodies.frozen(k + 1))) {
      ++close;
      const BallPair p{static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k + 1)};
      listed_close += std::binary_search(found[0].begin(), found[0].end(), p);
    }
  }
  EXPECT_GT(close, 250u) << "pairs within an ulp or so of the listing distance";
  EXPECT_GT(listed_close, 50u) << "some listed";
  EXPECT_LT(listed_close, close - 50u) << "some not";
  EXPECT_EQ(found[0], found[1]);
}

TEST(NeighbourList, ListsForEachWallTheMobileBallsWithinTheSkinOfIt) {
  std::mt19937_64 rng(8);
  World w = random_mixture(rng);
  w.walls.push_back({{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});        // floor
  w.walls.push_back({{0.0, 0.0, 8.0 * r}, {0.0, 0.0, -1.0}});   // lid
  NeighbourList list;
  list.configure(w, skin, r);
  list.rebuild(w);
  ASSERT_EQ(list.walls_listed(), 2u);
  std::size_t listed = 0;
  for (std::size_t wi = 0; wi < 2; ++wi) {
    std::vector<std::uint32_t> expected;
    for (std::uint32_t i = 0; i < w.balls.size(); ++i) {
      const double gap = dot(w.balls.position[i] - w.walls[wi].point, w.walls[wi].normal) - w.balls.radius[i];
      if (!w.bodies.frozen(w.balls.body[i]) && gap < skin) expected.push_back(i);
    }
    EXPECT_EQ(list.wall_candidates(wi), expected) << "wall " << wi;
    listed += expected.size();
  }
  EXPECT_GT(listed, 10u);  // the mixture has balls at and below both walls
}

TEST(NeighbourList, RebuildsWhenABallMovesHalfTheSkinAndNeverMissesAContact) {
  std::mt19937_64 rng(42);
  World w = random_mixture(rng);
  NeighbourList list;
  list.configure(w, skin, r);
  ASSERT_TRUE(list.update(w));  // first call builds
  int rebuilt_rounds = 0;
  for (int round = 0; round < 60; ++round) {
    // Four creeping rounds (random steps of 0.004 R, which rarely add up to skin/2 = 0.1 R before the next
    // jump) between jumps of up to 3 R, which always force a rebuild.
    const bool jump = round % 5 == 4;
    move_bodies(w, rng, jump ? 3.0 * r : 0.02 * skin);
    const bool rebuilt = list.update(w);
    rebuilt_rounds += rebuilt ? 1 : 0;
    if (jump) {
      EXPECT_TRUE(rebuilt) << "round " << round;
    }
    expect_well_formed(w, list);
    if (rebuilt) {
      EXPECT_EQ(list_pairs(list), brute_force_pairs(w, skin)) << "round " << round;
    }
    // The Verlet guarantee: every touching pair is in the list, rebuilt or not.
    const auto listed = list_pairs(list);
    for (const auto& p : brute_force_pairs(w, 0.0)) {
      EXPECT_TRUE(std::binary_search(listed.begin(), listed.end(), p))
          << "touching pair " << p.a << "," << p.b << " missing in round " << round;
    }
  }
  std::printf("rebuilt in %d of 60 rounds (%llu builds)\n", rebuilt_rounds,
              static_cast<unsigned long long>(list.rebuild_count()));
  EXPECT_LT(rebuilt_rounds, 40);  // creeping rounds mostly reuse the list
}

TEST(NeighbourList, RefusesADomainShorterThanThreeInteractionRanges) {
  World w = testing::empty_world({0.0, 0.0, 0.0}, {5.0 * r, 12.0 * r, 8.0 * r});
  add_body(w, CompositeShape::sphere(r), 2650.0, {});
  NeighbourList list;
  EXPECT_THROW(list.configure(w, skin, r), std::invalid_argument);  // 5 r < 3 (2 r + skin)
  EXPECT_THROW(list.configure(w, 0.0, r), std::invalid_argument);
}

TEST(NeighbourList, SurvivingPairsKeepTheirSpringThroughRebuildAndPeriodicWrapping) {
  std::mt19937_64 rng(9);
  World w = random_mixture(rng);
  NeighbourList list;
  list.configure(w, skin, r);
  list.rebuild(w);
  // Tag each pair's spring with its identity.
  std::map<BallPair, Vec3> tagged;
  for (std::size_t p = 0; p < list.size(); ++p) {
    const BallPair key{list.first()[p], list.second()[p]};
    list.springs()[p] = {1.0 + key.a, 1.0 + key.b, 0.5};
    tagged[key] = list.springs()[p];
  }
  // Push every mobile body across the nearest x face and back into the box by wrapping (x -> x +- L, a pure
  // relabelling of its image), then jiggle it a little so that some pairs end and others begin.
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    if (w.bodies.frozen(i)) continue;
    Vec3& x = w.bodies.position[i];
    x.x += x.x < 0.5 * w.box.length_x() ? w.box.length_x() : -w.box.length_x();
    x = w.box.wrap(x + 0.3 * r * Vec3{u(rng), u(rng), u(rng)});
  }
  update_derived_state(w);
  NeighbourList copy = list;  // the same rebuild by two threads inside a parallel region: the same springs
  list.rebuild(w);
  EXPECT_EQ(list_pairs(list), brute_force_pairs(w, skin));
#pragma omp parallel num_threads(2)
  copy.rebuild_part(w, this_thread_part(), nullptr);
  ASSERT_EQ(list_pairs(copy), list_pairs(list));
  for (std::size_t p = 0; p < list.size(); ++p) EXPECT_EQ(copy.springs()[p], list.springs()[p]) << "pair " << p;
  std::size_t kept = 0, fresh = 0;
  for (std::size_t p = 0; p < list.size(); ++p) {
    const BallPair key{list.first()[p], list.second()[p]};
    const auto it = tagged.find(key);
    if (it != tagged.end()) {
      EXPECT_EQ(list.springs()[p], it->second) << key.a << "," << key.b;
      ++kept;
    } else {
      EXPECT_EQ(list.springs()[p], Vec3{}) << key.a << "," << key.b;
      ++fresh;
    }
  }
  std::printf("after the rebuild: %zu pairs kept their spring, %zu new pairs start from zero\n", kept, fresh);
  EXPECT_GT(kept, 100u);
  EXPECT_GT(fresh, 10u);
}

}  // namespace
}  // namespace sheetflow
