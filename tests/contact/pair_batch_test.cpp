// Shows that the batched pair loop (the law over batches of touching pairs, pair_batch.hpp) gives the forces,
// torques, springs and counts of the plain definition: each listed pair on its own, in list order, with the
// hidden-cap test in its written form (SPEC §3). The bed has several batches' worth of contacts, pairs on hidden
// caps and pairs with a fixed grain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "../testing/scene.hpp"
#include "sheetflow/contact/contact_forces.hpp"
#include "sheetflow/contact/laws/linear_spring_dashpot.hpp"
#include "sheetflow/contact/neighbour_list.hpp"

namespace sheetflow {
namespace {

constexpr double r1 = 0.5e-3;  // m
constexpr double dt = 1e-6;    // s

struct PairTotals {
  std::vector<Vec3> force, torque, springs;
  std::uint64_t contacts = 0, hidden = 0;
};

bool visible(const World& w, std::uint32_t ball, const Vec3& arm) {
  const int side = w.balls.cap_side[ball];
  const std::uint32_t body = w.balls.body[ball];
  return side == 0 || side * (dot(w.bodies.axis[body], arm) - w.balls.cap_plane[ball]) >= 0.0;
}

// One pair at a time, straight from SPEC §3 (contact point mid-overlap, arms from the CMs).
PairTotals one_pair_at_a_time(const World& w, const NeighbourList& list, const LinearSpringDashpot& law) {
  PairTotals t{std::vector<Vec3>(w.bodies.size()), std::vector<Vec3>(w.bodies.size()), list.springs(), 0, 0};
  const auto& b = w.bodies;
  for (std::size_t p = 0; p < list.size(); ++p) {
    const std::uint32_t i = list.first()[p], j = list.second()[p];
    const Vec3 d = w.box.minimum_image(w.balls.position[j] - w.balls.position[i]);
    const double ri = w.balls.radius[i], rj = w.balls.radius[j], dist = norm(d);
    if (dist >= ri + rj) {
      t.springs[p] = Vec3{};
      continue;
    }
    const double overlap = ri + rj - dist;
    const Vec3 n = d / dist;
    const std::uint32_t bi = w.balls.body[i], bj = w.balls.body[j];
    const Vec3 arm_i = w.balls.position[i] - b.position[bi] + (ri - 0.5 * overlap) * n;
    const Vec3 arm_j = w.balls.position[j] - b.position[bj] - (rj - 0.5 * overlap) * n;
    if (!visible(w, i, arm_i) || !visible(w, j, arm_j)) {
      t.springs[p] = Vec3{};
      ++t.hidden;
      continue;
    }
    const Vec3 vc = b.velocity[bi] + cross(b.angular_velocity[bi], arm_i) - b.velocity[bj] -
                    cross(b.angular_velocity[bj], arm_j);
    const Vec3 f = law.force(overlap, n, vc, 1.0 / (b.inv_mass[bi] + b.inv_mass[bj]), t.springs[p], dt);
    t.force[bi] += f;
    t.force[bj] -= f;
    t.torque[bi] += cross(arm_i, f);
    t.torque[bj] -= cross(arm_j, f);
    ++t.contacts;
  }
  return t;
}

double largest(const std::vector<Vec3>& v) {
  double m = 0.0;
  for (const Vec3& x : v) m = std::max(m, norm(x));
  return m;
}

TEST(PairBatch, TheBatchedLoopGivesTheForcesOfOnePairAtATime) {
  World w = testing::crowded_grains(r1, 11);
  LinearSpringDashpotParams params;
  params.normal_stiffness = 8000.0;
  const LinearSpringDashpot law(params);
  NeighbourList list;
  list.configure(w, 0.2 * r1, r1);
  list.rebuild(w);
  WallHistory no_walls;
  w.walls.clear();  // pairs only
  no_walls.resize(0, w.balls.size());
  // Three evaluations: springs build up, some pairs slide, and each is compared with the definition.
  for (int call = 0; call < 3; ++call) {
    const PairTotals expected = one_pair_at_a_time(w, list, law);
    std::fill(w.bodies.force.begin(), w.bodies.force.end(), Vec3{});
    std::fill(w.bodies.torque.begin(), w.bodies.torque.end(), Vec3{});
    const ContactStats got = add_contact_forces(w, list, no_walls, law, {}, dt);
    ASSERT_GT(got.contacts, 3 * PairBatch::kCapacity) << "several batches";
    ASSERT_GT(got.hidden_dropped, 0u) << "some pairs on hidden caps";
    EXPECT_EQ(got.contacts, expected.contacts);
    EXPECT_EQ(got.hidden_dropped, expected.hidden);
    const double fs = largest(expected.force), ts = largest(expected.torque), ss = largest(expected.springs);
    ASSERT_GT(fs, 0.0);
    ASSERT_GT(ss, 0.0);
    for (std::size_t k = 0; k < w.bodies.size(); ++k) {
      EXPECT_LT(norm(w.bodies.force[k] - expected.force[k]), 1e-12 * fs) << "body " << k << ", call " << call;
      EXPECT_LT(norm(w.bodies.torque[k] - expected.torque[k]), 1e-12 * ts) << "body " << k << ", call " << call;
    }
    for (std::size_t p = 0; p < list.size(); ++p) {
      EXPECT_LT(norm(list.springs()[p] - expected.springs[p]), 1e-12 * ss) << "pair " << p << ", call " << call;
      if (expected.springs[p] == Vec3{}) {
        EXPECT_EQ(list.springs()[p], Vec3{}) << "a pair apart keeps no history";
      }
    }
  }
}

}  // namespace
}  // namespace sheetflow
