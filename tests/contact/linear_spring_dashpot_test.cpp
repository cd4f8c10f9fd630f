// Unit tests of the linear spring-dashpot evaluator (SPEC §3, Cundall & Strack 1979): the normal force, that it
// only repels, the elastic tangential spring, the Coulomb cap, the spring rescale on slip and the rotation of
// the spring into the current tangent plane.
#include "sheetflow/contact/laws/linear_spring_dashpot.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sheetflow {
namespace {

constexpr double kn = 9.0e3, m = 1.7e-4, dt = 1.0e-5;

LinearSpringDashpotParams params(double e = 0.8, double mu = 0.5, double damping_ratio = 0.5) {
  LinearSpringDashpotParams p;
  p.normal_stiffness = kn;
  p.restitution = e;
  p.friction = mu;
  p.tangential_damping_ratio = damping_ratio;
  return p;
}

double gamma_n(double e) {
  return 2.0 * damping_factor(e) * std::sqrt(m * kn);
}

const Vec3 n{0.0, 0.0, 1.0};  // from a to b
const Vec3 t{1.0, 0.0, 0.0};  // a tangent

TEST(LinearSpringDashpot, NormalForceIsSpringPlusDashpotPushingTheBallsApart) {
  const LinearSpringDashpot law(params());
  for (const double vn : {-0.3, 0.0, 0.7}) {
    Vec3 spring{};
    const double overlap = 2.0e-5;
    const Vec3 f = law.force(overlap, n, vn * n, m, spring, dt);
    const double fn = kn * overlap + gamma_n(0.8) * vn;
    EXPECT_NEAR(f.z, -fn, 1e-12 * fn);  // on a, away from b
    EXPECT_EQ(f.x, 0.0);
    EXPECT_EQ(f.y, 0.0);
  }
}

TEST(LinearSpringDashpot, DampingScalesWithTheSquareRootOfTheReducedMass) {
  const LinearSpringDashpot law(params());
  Vec3 s1{}, s2{};
  const double f1 = -law.force(0.0, n, n, m, s1, dt).z;
  const double f4 = -law.force(0.0, n, n, 4.0 * m, s2, dt).z;
  EXPECT_NEAR(f4 / f1, 2.0, 1e-12);
  EXPECT_NEAR(f1, gamma_n(0.8), 1e-12 * f1);
}

TEST(LinearSpringDashpot, NormalForceIsRepulsiveOnly) {
  // Separating fast at small overlap: k delta + gamma v < 0 is clamped to no force at all, tangential included.
  const LinearSpringDashpot law(params());
  Vec3 spring{};
  const double overlap = 1.0e-7;
  const Vec3 f = law.force(overlap, n, -1.0 * n + 0.5 * t, m, spring, dt);
  EXPECT_LT(kn * overlap - gamma_n(0.8) * 1.0, 0.0);
  EXPECT_EQ(f, Vec3{});
}

TEST(LinearSpringDashpot, TangentialStiffnessDefaultsToTwoSeventhsOfTheNormal) {
  EXPECT_DOUBLE_EQ(LinearSpringDashpot(params()).tangential_stiffness(), 2.0 / 7.0 * kn);
  LinearSpringDashpotParams p = params();
  p.tangential_stiffness = 1234.0;
  EXPECT_DOUBLE_EQ(LinearSpringDashpot(p).tangential_stiffness(), 1234.0);
}

TEST(LinearSpringDashpot, StickingSpringIsElasticAndReturnsWhenTheSlipReverses) {
  // No tangential damping; slip at 1 mm/s for 10 steps stretches the spring by 1e-7 m, reversing undoes it.
  const LinearSpringDashpot law(params(0.8, 0.5, 0.0));
  const double kt = law.tangential_stiffness();
  Vec3 spring{};
  const double overlap = 1.0e-4;  // F_n = 0.9 N, cap 0.45 N; the spring force stays far below
  Vec3 f{};
  for (int k = 0; k < 10; ++k) f = law.force(overlap, n, 1.0e-3 * t, m, spring, dt);
  EXPECT_NEAR(spring.x, 1.0e-7, 1e-20);
  EXPECT_NEAR(f.x, -kt * 1.0e-7, 1e-15);
  for (int k = 0; k < 10; ++k) f = law.force(overlap, n, -1.0e-3 * t, m, spring, dt);
  EXPECT_NEAR(spring.x, 0.0, 1e-20);
  EXPECT_NEAR(f.x, 0.0, 1e-15);
}

TEST(LinearSpringDashpot, TangentialForceIsCappedAtCoulombAgainstTheSlip) {
  const double mu = 0.3;
  const LinearSpringDashpot law(params(0.8, mu));
  const double overlap = 1.0e-5;
  const Vec3 slip = 2.0 * t + Vec3{0.0, 1.0, 0.0};  // the dashpot alone exceeds the cap
  Vec3 spring{};
  for (int k = 0; k < 50; ++k) {
    const Vec3 f = law.force(overlap, n, slip, m, spring, dt);
    const double fn = kn * overlap;
    const Vec3 ft{f.x, f.y, 0.0};
    EXPECT_NEAR(norm(ft), mu * fn, 1e-12 * fn);
    EXPECT_NEAR(dot(ft, slip) / (norm(ft) * norm(slip)), -1.0, 1e-12);
  }
}

TEST(LinearSpringDashpot, SpringIsRescaledOnSlipToMatchTheCoulombForce) {
  // Without tangential damping the spring after a slip has length mu F_n / k_t, so when the slip stops the
  // contact holds exactly the Coulomb force (static friction at its limit), no more.
  const double mu = 0.4;
  const LinearSpringDashpot law(params(0.8, mu, 0.0));
  const double kt = law.tangential_stiffness();
  const double overlap = 1.0e-5, fn = kn * overlap;
  Vec3 spring{};
  for (int k = 0; k < 20; ++k) law.force(overlap, n, 0.5 * t, m, spring, dt);  // 1e-4 m of slip >> 1.4e-5 m
  EXPECT_NEAR(norm(spring), mu * fn / kt, 1e-12 * mu * fn / kt);
  EXPECT_GT(spring.x, 0.0);
  const Vec3 f = law.force(overlap, n, Vec3{}, m, spring, dt);
  EXPECT_NEAR(f.x, -mu * fn, 1e-12 * fn);

  // With damping the stored spring plus the dashpot lie on the cone: -k_t xi - gamma_t v_t = F_t.
  const LinearSpringDashpot damped(params(0.8, mu, 0.5));
  Vec3 s2{};
  const Vec3 v = 0.05 * t;
  Vec3 f2{};
  for (int k = 0; k < 100; ++k) f2 = damped.force(overlap, n, v, m, s2, dt);
  const double gamma_t = 0.5 * gamma_n(0.8);
  const Vec3 recomputed = -damped.tangential_stiffness() * s2 - gamma_t * v;
  EXPECT_NEAR(recomputed.x, f2.x, 1e-12 * fn);
  EXPECT_NEAR(std::abs(f2.x), mu * fn, 1e-12 * fn);
}

TEST(LinearSpringDashpot, SpringTurnsIntoTheNewTangentPlaneKeepingItsLength) {
  // Load the spring along x with n = z, then tilt the contact normal by 30 deg about y: the spring must lie
  // in the new tangent plane with its old length (no slip in this step).
  const LinearSpringDashpot law(params(0.8, 0.5, 0.0));
  const double overlap = 1.0e-4;
  Vec3 spring{2.0e-7, 0.0, 0.0};
  const double a = 0.5235987755982988;
  const Vec3 tilted{std::sin(a), 0.0, std::cos(a)};
  const Vec3 f = law.force(overlap, tilted, Vec3{}, m, spring, dt);
  EXPECT_NEAR(dot(spring, tilted), 0.0, 1e-22);
  EXPECT_NEAR(norm(spring), 2.0e-7, 1e-20);
  EXPECT_GT(spring.x, 0.0);
  const Vec3 ft = f + (kn * overlap) * tilted;
  EXPECT_NEAR(norm(ft), law.tangential_stiffness() * 2.0e-7, 1e-15);
}

}  // namespace
}  // namespace sheetflow
