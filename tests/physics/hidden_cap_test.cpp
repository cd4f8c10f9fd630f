// Shows the hidden-cap filter of SPEC §3: two beach-sand composites pushed together at the neck, so that a ball
// of one reaches the cap of the other's ball 1 that lies inside its ball 2, have the contacts the plane test in
// the body frame predicts (counted independently here), with the filter on and off; also for random pairs.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "../testing/scene.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double R1 = 1.0e-3;  // m

struct Pose {
  Vec3 position;  // CM
  Quat orientation;
};

// Ball k (0: ball 1, 1: ball 2) of a beach-sand body, from the shape's disc-frame definition (SPEC §1).
struct BallGeom {
  Vec3 centre;
  double radius;
  int index;  // 0 or 1
};
std::array<BallGeom, 2> balls_of(const CompositeShape& s, const Pose& p) {
  auto at = [&](double z_disc) { return p.position + rotate(p.orientation, {0.0, 0.0, z_disc - s.z_cm()}); };
  return {BallGeom{at(s.ball1_centre_z()), s.r1(), 0}, BallGeom{at(s.ball2_centre_z()), s.r2(), 1}};
}

// SPEC §3 plane test: a contact point on ball 1 counts if z <= 0 in the body's disc frame, on ball 2 if z >= 0.
bool visible(const CompositeShape& s, const Pose& p, int ball, const Vec3& point) {
  const double z_disc = rotate_inverse(p.orientation, point - p.position).z + s.z_cm();
  return ball == 0 ? z_disc <= 0.0 : z_disc >= 0.0;
}

struct Counts {
  int overlapping = 0;  // ball pairs with positive overlap (the contacts without the filter)
  int visible = 0;      // of which the contact point passes the plane test on both balls
};

// Contact point at the middle of the overlap on the line of centres.
Counts expected_counts(const CompositeShape& s, const Pose& a, const Pose& b) {
  Counts c;
  for (const BallGeom& ba : balls_of(s, a)) {
    for (const BallGeom& bb : balls_of(s, b)) {
      const Vec3 d = bb.centre - ba.centre;
      const double overlap = ba.radius + bb.radius - norm(d);
      if (overlap <= 0.0) continue;
      ++c.overlapping;
      const Vec3 point = ba.centre + (ba.radius - 0.5 * overlap) * (d / norm(d));
      if (visible(s, a, ba.index, point) && visible(s, b, bb.index, point)) ++c.visible;
    }
  }
  return c;
}

ContactStats engine_counts(const CompositeShape& s, const Pose& a, const Pose& b, bool filter) {
  World w = testing::empty_world({-10.0 * R1, -10.0 * R1, -10.0 * R1}, {10.0 * R1, 10.0 * R1, 10.0 * R1});
  for (const Pose& p : {a, b}) {
    BodyInit init;
    init.position = p.position;
    init.orientation = p.orientation;
    add_body(w, s, 2650.0, init);
  }
  const Simulation sim(std::move(w), ContactLaw{LinearSpringDashpot{LinearSpringDashpotParams{}}},
                       EngineOptions{1.0e-6, 0.1 * R1, {filter}});
  return sim.contact_stats();  // forces (and counts) are computed on construction
}

// Rotation that takes the body axis z to the unit vector u.
Quat axis_to(const Vec3& u) {
  const Vec3 z{0.0, 0.0, 1.0};
  const Vec3 c = cross(z, u);
  const double s = norm(c);
  if (s < 1e-15) return dot(z, u) > 0.0 ? Quat{} : axis_angle({1.0, 0.0, 0.0}, pi);
  return axis_angle(c / s, std::atan2(s, dot(z, u)));
}

TEST(CompositesTouchingAtTheNeck, DropTheContactOnTheHiddenCap) {
  const CompositeShape s = testing::beach_sand(R1);
  // Body A upright at the origin. Body B points its small ball 2 at A's neck: B's ball 2 centre sits at
  // 20 deg from A's axis as seen from A's ball-1 centre, 0.05 R1 inside A's ball 1 -- and then, the neck being
  // concave, deep inside A's ball 2 as well. The contact point on A's ball 1 lies just above A's joining plane,
  // on the cap hidden inside A's ball 2.
  const Pose a{{0.0, 0.0, 0.0}, Quat{}};
  const auto a_balls = balls_of(s, a);
  const Vec3 dir{std::sin(20.0 * pi / 180.0), 0.0, std::cos(20.0 * pi / 180.0)};
  const Vec3 b2_centre = a_balls[0].centre + (s.r1() + s.r2() - 0.05 * R1) * dir;
  const Quat qb = axis_to(-dir);  // B's axis (ball 1 -> ball 2) points back at A
  const double b2_from_cm = s.ball2_centre_z() - s.z_cm();
  const Pose b{b2_centre - rotate(qb, {0.0, 0.0, b2_from_cm}), qb};

  const Counts expected = expected_counts(s, a, b);
  // The scene is the intended one: B2 overlaps A1 (on its hidden cap) and A2 (visibly); B1 touches nothing.
  EXPECT_EQ(expected.overlapping, 2);
  EXPECT_EQ(expected.visible, 1);

  const ContactStats off = engine_counts(s, a, b, false);
  const ContactStats on = engine_counts(s, a, b, true);
  std::printf(
      "neck contact: %d overlapping ball pairs, %d visible; engine: filter off %llu contacts, on %llu "
      "(%llu dropped)\n",
      expected.overlapping, expected.visible, static_cast<unsigned long long>(off.contacts),
      static_cast<unsigned long long>(on.contacts), static_cast<unsigned long long>(on.hidden_dropped));
  EXPECT_EQ(off.contacts, static_cast<std::uint64_t>(expected.overlapping));
  EXPECT_EQ(off.hidden_dropped, 0u);
  EXPECT_EQ(on.contacts, static_cast<std::uint64_t>(expected.visible));
  EXPECT_EQ(on.hidden_dropped, static_cast<std::uint64_t>(expected.overlapping - expected.visible));
}

TEST(CompositesTouchingAtTheNeck, SideBySideNecksKeepEveryContact) {
  // Two upright grains side by side, ball 1 against ball 1 below the planes: nothing is hidden.
  const CompositeShape s = testing::beach_sand(R1);
  const Pose a{{0.0, 0.0, 0.0}, Quat{}};
  const Pose b{{1.96 * R1, 0.0, 0.0}, Quat{}};
  const Counts expected = expected_counts(s, a, b);
  EXPECT_EQ(expected.overlapping, 1);
  EXPECT_EQ(expected.visible, 1);
  EXPECT_EQ(engine_counts(s, a, b, true).contacts, 1u);
  EXPECT_EQ(engine_counts(s, a, b, false).contacts, 1u);
}

TEST(CompositesTouchingAtTheNeck, RandomPairsHaveThePlaneTestCounts) {
  // Random relative poses from grazing to deep interpenetration: the engine's counts equal the independent
  // plane test for every one.
  const CompositeShape s = testing::beach_sand(R1);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int total_overlapping = 0, total_visible = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Pose a{{0.0, 0.0, 0.0}, testing::random_orientation(rng)};
    const Pose b{(0.8 + 1.9 * u(rng)) * R1 * testing::random_unit_vector(rng), testing::random_orientation(rng)};
    const Counts expected = expected_counts(s, a, b);
    const ContactStats on = engine_counts(s, a, b, true);
    const ContactStats off = engine_counts(s, a, b, false);
    ASSERT_EQ(off.contacts, static_cast<std::uint64_t>(expected.overlapping)) << "trial " << trial;
    ASSERT_EQ(on.contacts, static_cast<std::uint64_t>(expected.visible)) << "trial " << trial;
    ASSERT_EQ(on.hidden_dropped, static_cast<std::uint64_t>(expected.overlapping - expected.visible));
    total_overlapping += expected.overlapping;
    total_visible += expected.visible;
  }
  std::printf("400 random pairs: %d overlapping ball pairs, %d pass the plane test\n", total_overlapping,
              total_visible);
  EXPECT_GT(total_overlapping - total_visible, 20);  // the filter was exercised
}

}  // namespace
}  // namespace sheetflow
