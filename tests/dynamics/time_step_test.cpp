// Shows that the time step comes from the contact the law really computes (SPEC §3): the damping gives the set
// restitution for the repulsive-only force, t_c is the damped oscillator's half period, and a user dt above
// t_c/10 is refused with a message naming the case key.
#include "sheetflow/dynamics/time_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "sheetflow/contact/laws/linear_spring_dashpot.hpp"
#include "sheetflow/shape/composite_shape.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;

// The normal damping coefficient the law actually applies: at zero overlap and unit approach speed the
// force is gamma_n * 1.
double law_gamma_n(double kn, double e, double m) {
  LinearSpringDashpotParams p;
  p.normal_stiffness = kn;
  p.restitution = e;
  Vec3 spring{};
  const Vec3 f = LinearSpringDashpot(p).force(0.0, {0.0, 0.0, 1.0}, {0.0, 0.0, 1.0}, m, spring, 1.0e-9);
  return -f.z;
}

// Independent reference: m x'' = -F(x, x') for a head-on contact, by classical RK4 at 1e5 steps per t_c,
// from x = 0, x' = v0. Returns the time the contact ends and the exit speed ratio.
struct Oscillation {
  double duration = 0.0;
  double restitution = 0.0;
};
template <class Force>
Oscillation integrate_contact(double m, double v0, double h, Force force, bool ends_when_force_vanishes) {
  double x = 0.0, v = v0, t = 0.0;
  auto acc = [&](double xx, double vv) { return -force(xx, vv) / m; };
  for (;;) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    const bool ended = ends_when_force_vanishes ? (vn < 0.0 && force(xn, vn) <= 0.0) : xn <= 0.0;
    if (ended) {
      // Linear interpolation of the crossing inside the last step.
      const double fa = ends_when_force_vanishes ? force(x, v) : x;
      const double fb = ends_when_force_vanishes ? force(xn, vn) : xn;
      const double s = fa / (fa - fb);
      return {t + s * h, -(v + s * (vn - v)) / v0};
    }
    x = xn;
    v = vn;
    t += h;
  }
}

TEST(ContactDuration, IsTheHalfPeriodOfTheLawsDampedOscillator) {
  const double kn = 9.0e3, m = 1.7e-4;
  for (const double e : {0.3, 0.5, 0.8, 0.95, 1.0}) {
    const double gamma = law_gamma_n(kn, e, m);
    // Closed form of the damped oscillator m x'' + gamma x' + k x = 0: half period pi / omega_d.
    const double closed = pi / std::sqrt(kn / m - std::pow(gamma / (2.0 * m), 2));
    const double tc = contact_duration(kn, e, m);
    const Oscillation osc = integrate_contact(
        m, 1.0, tc * 1e-5, [&](double x, double v) { return kn * x + gamma * v; }, false);
    std::printf("e=%.2f: t_c = %.9e s, closed form %.9e, RK4 half period %.9e\n", e, tc, closed, osc.duration);
    EXPECT_NEAR(tc / closed, 1.0, 1e-12);
    EXPECT_NEAR(osc.duration / tc, 1.0, 1e-6);
  }
  EXPECT_NEAR(contact_duration(kn, 1.0, m), pi * std::sqrt(m / kn), 1e-15);
}

TEST(DampingFactor, GivesTheSetRestitutionForTheRepulsiveOnlyForce) {
  // F_n = max(0, k delta + gamma v): the bodies part when the force, not the overlap, returns to zero.
  const double kn = 9.0e3, m = 1.7e-4;
  for (const double e : {0.1, 0.3, 0.5, 0.8, 0.95, 0.999}) {
    const double gamma = law_gamma_n(kn, e, m);
    EXPECT_NEAR(gamma, 2.0 * damping_factor(e) * std::sqrt(m * kn), 1e-12 * gamma);
    const double h = pi * std::sqrt(m / kn) * 1e-5;
    const Oscillation osc = integrate_contact(
        m, 1.0, h, [&](double x, double v) { return std::max(0.0, kn * x + gamma * v); }, true);
    std::printf("e=%.3f: damping ratio %.6f, RK4 rebound of the repulsive-only law %.7f\n", e, damping_factor(e),
                osc.restitution);
    EXPECT_NEAR(osc.restitution, e, 1e-6);
  }
  EXPECT_EQ(damping_factor(1.0), 0.0);
  EXPECT_THROW(damping_factor(0.0), std::invalid_argument);
  EXPECT_THROW(damping_factor(1.5), std::invalid_argument);
}

TEST(ContactDuration, IsRefusedForAnOverdampedContact) {
  // Below e = exp(-2) the repulsive-only law needs damping ratio >= 1: there is no half period.
  EXPECT_GT(damping_factor(0.1), 1.0);
  EXPECT_THROW(contact_duration(9.0e3, 0.1, 1.0e-4), std::invalid_argument);
}

TEST(ChooseTimeStep, DividesTheContactDurationByTheStepsPerContact) {
  const TimeStepChoice c = choose_time_step(1.0e-3, 50.0, std::nullopt);
  EXPECT_DOUBLE_EQ(c.dt, 2.0e-5);
  EXPECT_DOUBLE_EQ(c.contact_duration, 1.0e-3);
  EXPECT_DOUBLE_EQ(c.steps_per_contact(), 50.0);
  EXPECT_THROW(choose_time_step(1.0e-3, 9.0, std::nullopt), std::invalid_argument);
}

TEST(ChooseTimeStep, AcceptsAUserStepUpToOneTenthOfTheContactDuration) {
  EXPECT_DOUBLE_EQ(choose_time_step(1.0e-3, 50.0, 1.0e-4).dt, 1.0e-4);
  EXPECT_DOUBLE_EQ(choose_time_step(1.0e-3, 50.0, 3.0e-5).dt, 3.0e-5);
}

TEST(ChooseTimeStep, RefusesAUserStepAboveOneTenthOfTheContactDurationNamingTheKey) {
  for (const std::string key : {"time.dt_s", "settle.dt_s"}) {
    try {
      choose_time_step(1.0e-3, 50.0, 1.0001e-4, key);
      ADD_FAILURE() << "dt > t_c/10 accepted";
    } catch (const std::invalid_argument& err) {
      const std::string what = err.what();
      EXPECT_NE(what.find(key), std::string::npos) << what;
      EXPECT_NE(what.find("t_c/10"), std::string::npos) << what;
    }
  }
  EXPECT_THROW(choose_time_step(1.0e-3, 50.0, 0.0), std::invalid_argument);
  EXPECT_THROW(choose_time_step(1.0e-3, 50.0, -1.0e-5), std::invalid_argument);
}

TEST(LightestPairReducedMass, PairsTheTwoLightestMobileBodies) {
  World w;
  w.box.hi = {1.0, 1.0, 1.0};
  const double rho = 2650.0;
  const auto big = CompositeShape::sphere(0.02), small = CompositeShape::sphere(0.01);
  const double mb = big.mass(rho), ms = small.mass(rho);
  BodyInit frozen;
  frozen.frozen = true;
  add_body(w, CompositeShape::sphere(0.005), rho, frozen);  // fixed balls do not count
  EXPECT_THROW(lightest_pair_reduced_mass(w.bodies), std::invalid_argument);
  add_body(w, big, rho, {});
  EXPECT_DOUBLE_EQ(lightest_pair_reduced_mass(w.bodies), mb);  // alone against a wall: m* = M
  add_body(w, big, rho, {});
  EXPECT_DOUBLE_EQ(lightest_pair_reduced_mass(w.bodies), 0.5 * mb);
  add_body(w, small, rho, {});
  EXPECT_DOUBLE_EQ(lightest_pair_reduced_mass(w.bodies), ms * mb / (ms + mb));
  add_body(w, small, rho, {});
  EXPECT_DOUBLE_EQ(lightest_pair_reduced_mass(w.bodies), 0.5 * ms);
}

}  // namespace
}  // namespace sheetflow
