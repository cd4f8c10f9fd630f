// Shows that the batched pair loop (the law over batches of touching pairs, pair_batch.hpp) gives the forces,
// torques, springs and counts of the plain definition: each listed pair on its own, in list order, with the
// hidden-cap test in its written form (SPEC §3). The bed has several batches' worth of contacts, pairs on hidden
// caps and pairs with a fixed grain. A bed of spheres takes a shorter gather (no offsets, no caps) with the same
// bits, and the AVX-512 gather fills the rows of the build's own, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "../testing/scene.hpp"
#include "sheetflow/contact/contact_forces.hpp"
#include "sheetflow/contact/laws/linear_spring_dashpot.hpp"
#include "sheetflow/contact/neighbour_list.hpp"
#include "sheetflow/parallel/wide_simd.hpp"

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

const LinearSpringDashpot& test_law() {
  static const LinearSpringDashpot law([] {
    LinearSpringDashpotParams params;
    params.normal_stiffness = 8000.0;
    return params;
  }());
  return law;
}

// The Verlet list of w's balls, built.
NeighbourList built_list(const World& w) {
  NeighbourList list;
  list.configure(w, 0.2 * r1, r1);
  list.rebuild(w);
  return list;
}

// Three evaluations of the batched loop over w's pairs (springs build up, some pairs slide), each compared with
// the definition. centred: a bed of spheres, which the list takes for centred (the shorter gather).
void expect_the_forces_of_one_pair_at_a_time(World w, bool centred) {
  const LinearSpringDashpot& law = test_law();
  NeighbourList list = built_list(w);
  ASSERT_EQ(list.centred_balls(), centred) << "only balls at their bodies' centres, without caps, are centred";
  WallHistory no_walls;
  w.walls.clear();  // pairs only
  no_walls.resize(0, w.balls.size());
  for (int call = 0; call < 3; ++call) {
    const PairTotals expected = one_pair_at_a_time(w, list, law);
    std::fill(w.bodies.force.begin(), w.bodies.force.end(), Vec3{});
    std::fill(w.bodies.torque.begin(), w.bodies.torque.end(), Vec3{});
    const ContactStats got = add_contact_forces(w, list, no_walls, law, {}, dt);
    ASSERT_GT(got.contacts, 3 * PairBatch::kCapacity) << "several batches";
    if (!centred) {
      ASSERT_GT(got.hidden_dropped, 0u) << "some pairs on hidden caps";
    }
    EXPECT_EQ(got.contacts, expected.contacts);
    EXPECT_EQ(got.hidden_dropped, expected.hidden);
    const double fs = largest(expected.force), ts = largest(expected.torque), ss = largest(expected.springs);
    ASSERT_GT(fs, 0.0);
    ASSERT_GT(ts, 0.0) << "sliding contacts turn the bodies";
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

TEST(PairBatch, TheBatchedLoopGivesTheForcesOfOnePairAtATime) {
  expect_the_forces_of_one_pair_at_a_time(testing::crowded_grains(r1, 11), /*centred=*/false);
}

TEST(PairBatch, ABedOfSpheresGivesTheForcesOfOnePairAtATime) {
  expect_the_forces_of_one_pair_at_a_time(testing::crowded_grains(r1, 11, /*spheres_only=*/true), /*centred=*/true);
}

TEST(PairBatch, OnlyABedOfBallsAtTheirBodiesCentresIsTakenForCentred) {
  NeighbourList list;
  EXPECT_FALSE(list.centred_balls()) << "before a build: the general loop";
  World grains = testing::crowded_grains(r1, 11);
  list.configure(grains, 0.2 * r1, r1);
  list.rebuild(grains);
  EXPECT_FALSE(list.centred_balls()) << "beach-sand grains have offset balls and caps";
  World spheres = testing::crowded_grains(r1, 11, true);
  NeighbourList sphere_list;
  sphere_list.configure(spheres, 0.2 * r1, r1);
  sphere_list.rebuild(spheres);
  EXPECT_TRUE(sphere_list.centred_balls());
  BodyInit far;
  far.position = {6.0 * r1, 6.0 * r1, 36.0 * r1};
  add_body(spheres, testing::beach_sand(r1), 2650.0, far);  // one grain among the spheres
  update_derived_state(spheres);
  sphere_list.rebuild(spheres);
  EXPECT_FALSE(sphere_list.centred_balls());
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// The batch's results, row by row and bit for bit, from the general gather and law and from the centred ones.
void expect_same_rows(const PairBatch& general, const PairBatch& centred, const char* form) {
  ASSERT_EQ(general.size, centred.size);
  ASSERT_EQ(general.rows, centred.rows);
  for (std::size_t k = 0; k < general.size; ++k) {
    const double* g[] = {general.fx + k,  general.fy + k,  general.fz + k,  general.tix + k, general.tiy + k,
                         general.tiz + k, general.tjx + k, general.tjy + k, general.tjz + k, general.nx + k,
                         general.ny + k,  general.nz + k,  general.overlap + k, general.visible + k,
                         general.sx + k,  general.sy + k,  general.sz + k};
    const double* c[] = {centred.fx + k,  centred.fy + k,  centred.fz + k,  centred.tix + k, centred.tiy + k,
                         centred.tiz + k, centred.tjx + k, centred.tjy + k, centred.tjz + k, centred.nx + k,
                         centred.ny + k,  centred.nz + k,  centred.overlap + k, centred.visible + k,
                         centred.sx + k,  centred.sy + k,  centred.sz + k};
    for (std::size_t q = 0; q < std::size(g); ++q)
      EXPECT_EQ(bits(*g[q]), bits(*c[q])) << form << ": row " << k << ", quantity " << q;
    EXPECT_EQ(general.body_i[k], centred.body_i[k]);
    EXPECT_EQ(general.body_j[k], centred.body_j[k]);
  }
}

TEST(PairBatch, TheCentredGatherGivesTheBitsOfTheGeneralOne) {
  World w = testing::crowded_grains(r1, 23, true);
  w.bodies.position[1] = w.bodies.position[0];  // two centres at one point: no normal, the contact is dropped
  update_derived_state(w);
  const LinearSpringDashpot& law = test_law();
  const NeighbourList list = built_list(w);
  // Springs of every size, some at the Coulomb limit: the law's sliding branch too.
  std::vector<Vec3> springs(list.size());
  for (std::size_t p = 0; p < springs.size(); ++p) {
    const auto x = static_cast<double>(p);
    springs[p] = Vec3{1e-6 * std::sin(1.0 + x), 2e-6 * std::cos(2.0 + x), 1e-7 * std::sin(3.0 * x)};
  }
  std::size_t contacts = 0, dropped = 0;
  for (int form = 0; form < 2; ++form) {
    if (form == 1 && !wide_simd_supported()) break;
    for (std::size_t p = 0; p < list.size();) {
      PairBatch g, c;
      const std::size_t next = detail::fill_touching(w, list.first().data(), list.second().data(), p, list.size(), g);
      c = g;
      if (g.size > 0) {
        std::vector<Vec3> sg = springs, sc = springs;
        detail::gather_touching(w, list.first().data(), list.second().data(), sg.data(), true, g);
        detail::gather_touching_centred(w, list.first().data(), list.second().data(), sc.data(), c);
#if SHEETFLOW_WIDE_SIMD
        if (form == 1) {
          detail::batch_forces_wide<LinearSpringDashpot, false>(law, dt, g, sg.data());
          detail::batch_forces_wide<LinearSpringDashpot, true>(law, dt, c, sc.data());
        }
#endif
        if (form == 0) {
          detail::batch_forces<LinearSpringDashpot, false>(law, dt, g, sg.data());
          detail::batch_forces<LinearSpringDashpot, true>(law, dt, c, sc.data());
        }
        expect_same_rows(g, c, form == 0 ? "the build's form" : "the AVX-512 form");
        for (std::size_t k = 0; k < g.size; ++k) dropped += g.visible[k] == 0.0;
        for (std::size_t q = 0; q < sg.size(); ++q)
          for (int a = 0; a < 3; ++a) EXPECT_EQ(bits(sg[q][a]), bits(sc[q][a])) << "spring " << q;
        contacts += g.size;
      }
      p = next;
    }
  }
  EXPECT_GT(contacts, 3 * PairBatch::kCapacity);
  EXPECT_EQ(dropped, wide_simd_supported() ? 2u : 1u) << "the pair of coincident centres, in each form";
}


// Every row the law reads, bit for bit, up to the batch's padded end, from the build's gather and the AVX-512 one.
void expect_same_gathered_rows(const PairBatch& own, const PairBatch& wide, bool centred, const char* what) {
  ASSERT_EQ(own.rows, wide.rows) << what;
  for (std::size_t k = 0; k < own.rows; ++k) {
    EXPECT_EQ(own.ball_i[k], wide.ball_i[k]) << what << ", row " << k;
    EXPECT_EQ(own.body_i[k], wide.body_i[k]) << what << ", row " << k;
    EXPECT_EQ(own.body_j[k], wide.body_j[k]) << what << ", row " << k;
    std::vector<const double*> a{own.dx,  own.dy,  own.dz,  own.ri,  own.rj,  own.sx,  own.sy,  own.sz,
                                 own.vix, own.viy, own.viz, own.vjx, own.vjy, own.vjz, own.wix, own.wiy,
                                 own.wiz, own.wjx, own.wjy, own.wjz, own.imi, own.imj};
    std::vector<const double*> b{wide.dx,  wide.dy,  wide.dz,  wide.ri,  wide.rj,  wide.sx,  wide.sy,  wide.sz,
                                 wide.vix, wide.viy, wide.viz, wide.vjx, wide.vjy, wide.vjz, wide.wix, wide.wiy,
                                 wide.wiz, wide.wjx, wide.wjy, wide.wjz, wide.imi, wide.imj};
    if (!centred) {
      a.insert(a.end(), {own.oix, own.oiy, own.oiz, own.ojx, own.ojy, own.ojz, own.aix, own.aiy, own.aiz, own.ajx,
                         own.ajy, own.ajz, own.pi, own.pj});
      b.insert(b.end(), {wide.oix, wide.oiy, wide.oiz, wide.ojx, wide.ojy, wide.ojz, wide.aix, wide.aiy, wide.aiz,
                         wide.ajx, wide.ajy, wide.ajz, wide.pi, wide.pj});
    }
    for (std::size_t q = 0; q < a.size(); ++q)
      EXPECT_EQ(bits(a[q][k]), bits(b[q][k])) << what << ": row " << k << ", quantity " << q;
  }
}

// The touching pairs of the whole list, batch after batch, as the distance test in the given form finds them.
std::vector<std::uint32_t> touching_pairs(const World& w, const NeighbourList& list, bool wide) {
  std::vector<std::uint32_t> found;
  for (std::size_t p = 0; p < list.size();) {
    PairBatch b;
    p = detail::fill_touching_in_form<false>(wide, w, list.first().data(), list.second().data(), p, list.size(), b);
    found.insert(found.end(), b.pair, b.pair + b.size);
  }
  return found;
}

TEST(PairBatch, TheWideTestFindsTheSamePairs) {
  if (!wide_simd_supported()) GTEST_SKIP() << "no AVX-512 here: the build's distance test is the only one";
  // Pairs of spheres set apart by their reach to within a few units in the last place, in every direction and
  // across the periodic sides: where a test rounding otherwise than the build's would decide otherwise.
  World w = testing::empty_world({0.0, 0.0, 0.0}, {12.0 * r1, 12.0 * r1, 40.0 * r1});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 400; ++k) {
    BodyInit a, b;
    a.position = {12.0 * r1 * u(rng), 12.0 * r1 * u(rng), 4.0 * r1 + 32.0 * r1 * u(rng)};
    const double phi = 2.0 * std::numbers::pi * u(rng), c = 2.0 * u(rng) - 1.0, s = std::sqrt(1.0 - c * c);
    const double reach = (k % 2 == 0 ? 2.0 : 1.8) * r1;
    const double apart = reach * (1.0 + 1e-16 * static_cast<double>(k % 9 - 4));
    b.position = w.box.wrap(a.position + apart * Vec3{s * std::cos(phi), s * std::sin(phi), c});
    add_body(w, CompositeShape::sphere(r1), 2650.0, a);
    add_body(w, CompositeShape::sphere(k % 2 == 0 ? r1 : 0.8 * r1), 2650.0, b);
  }
  update_derived_state(w);
  const NeighbourList list = built_list(w);
  std::size_t close = 0;
  for (std::size_t p = 0; p < list.size(); ++p) {
    const std::uint32_t i = list.first()[p], j = list.second()[p];
    const double reach = w.balls.radius[i] + w.balls.radius[j];
    close += std::abs(norm2(w.box.minimum_image(w.balls.position[j] - w.balls.position[i])) / (reach * reach) - 1.0) <
             1e-15;
  }
  const std::vector<std::uint32_t> own = touching_pairs(w, list, false), wide = touching_pairs(w, list, true);
  EXPECT_GT(close, 250u) << "pairs within an ulp or so of touching";
  EXPECT_GT(own.size(), 100u);
  EXPECT_LT(own.size(), list.size() - 100u) << "some touch, some do not";
  EXPECT_EQ(own, wide);
}

TEST(PairBatch, TheWideGatherGivesTheRowsOfTheBuildsOwn) {
  if (!wide_simd_supported()) GTEST_SKIP() << "no AVX-512 here: the build's gather is the only one";
#if SHEETFLOW_WIDE_SIMD
  for (const bool spheres : {false, true}) {
    World w = testing::crowded_grains(r1, 31, spheres);
    const NeighbourList list = built_list(w);
    ASSERT_EQ(list.centred_balls(), spheres);
    std::vector<Vec3> springs(list.size());  // distinct in every component, so that a swapped lane shows
    for (std::size_t p = 0; p < springs.size(); ++p) {
      const auto x = static_cast<double>(p);
      springs[p] = Vec3{1e-6 * std::sin(1.0 + x), 2e-6 * std::cos(2.0 + x), 1e-7 * std::sin(3.0 * x)};
    }
    std::size_t contacts = 0, across = 0, capped = 0;
    const std::uint32_t* first = list.first().data();
    const std::uint32_t* second = list.second().data();
    for (std::size_t p = 0; p < list.size();) {
      // The wide test's batch, then the build's over the same listed pairs: the same touching pairs.
      PairBatch wide_found, own;
      const std::size_t next =
          spheres ? detail::fill_touching_wide<true>(w, first, second, p, list.size(), wide_found)
                  : detail::fill_touching_wide<false>(w, first, second, p, list.size(), wide_found);
      ASSERT_EQ(detail::fill_touching(w, first, second, p, next, own), next);
      ASSERT_EQ(own.size, wide_found.size);
      if (own.size > 0) {
        for (const bool cap_filter : {false, true}) {  // the rows left: with caps
          PairBatch wide = wide_found;
          if (spheres) {
            detail::gather_touching_centred(w, first, second, springs.data(), own);
            detail::gather_touching_wide<true>(w, springs.data(), false, wide);
          } else {
            detail::gather_touching(w, first, second, springs.data(), cap_filter, own);
            detail::gather_touching_wide<false>(w, springs.data(), cap_filter, wide);
          }
          for (std::size_t k = 0; k < own.rows; ++k) EXPECT_EQ(own.pair[std::min(k, own.size - 1)], wide.pair[k]);
          expect_same_gathered_rows(own, wide, spheres,
                                    spheres ? "spheres" : cap_filter ? "grains" : "grains, no caps");
          if (spheres) break;
        }
        for (std::size_t k = 0; k < own.size; ++k) {
          const Vec3 raw = w.balls.position[second[own.pair[k]]] - w.balls.position[own.ball_i[k]];
          across += std::abs(own.dx[k] - raw.x) > r1 || std::abs(own.dy[k] - raw.y) > r1;
          capped += own.pi[k] != 0.0;
        }
        contacts += own.size;
      }
      p = next;
    }
    EXPECT_GT(contacts, 3 * PairBatch::kCapacity) << "several batches, the last ones padded";
    EXPECT_GT(across, 0u) << "pairs across the periodic sides: the minimum image in the rows";
    if (!spheres) {
      EXPECT_GT(capped, 0u) << "balls with a cap: the cap rows";
    }
  }
#endif
}

}  // namespace
}  // namespace sheetflow
