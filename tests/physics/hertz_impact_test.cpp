// Shows that the Hertz-Mindlin law (contact/laws/hertz_mindlin.hpp) gives Hertz's elastic impact — its
// duration and largest overlap in closed form — and rebounds with the set restitution at every impact speed,
// for a sphere on a wall and two mobile spheres; and that its force is Hertz's and Coulomb's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "../testing/scene.hpp"
#include "sheetflow/contact/laws/hertz_mindlin.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double R = 2.5e-3, rho = 2650.0, E = 5.0e7, nu = 0.3;  // m, kg/m^3, Pa, -

HertzMindlinParams params(double e) {
  HertzMindlinParams p;
  p.youngs_modulus = E;
  p.poisson_ratio = nu;
  p.restitution = e;
  p.friction = 0.5;
  return p;
}

struct Impact {
  double restitution = 0.0;
  double duration_s = 0.0;
  double max_overlap_m = 0.0;
  double dt = 0.0;
};

// One head-on impact at closing speed v0, no gravity: a sphere on a wall, or on a mobile sphere of 0.6 R
// (zero total momentum), with dt the contact duration at dt_speed (v0 by default) over steps_per_contact.
// The surfaces first touch `phase` of a step after the start.
Impact collide(bool on_wall, double e, double v0, double steps_per_contact, double phase, double dt_speed = 0.0) {
  const CompositeShape ball = CompositeShape::sphere(R), small = CompositeShape::sphere(0.6 * R);
  const double m = ball.mass(rho), ms = small.mass(rho);
  const double m_star = on_wall ? m : m * ms / (m + ms);
  const double r_star = on_wall ? R : R * 0.6 * R / (1.6 * R);
  const HertzMindlin law(params(e));
  Impact out;
  out.dt = hertz_contact_duration(law.damping_coefficient(), law.effective_modulus(), r_star, m_star,
                                  dt_speed > 0.0 ? dt_speed : v0) /
           steps_per_contact;
  World w = testing::empty_world({0.0, 0.0, 0.0}, {20.0 * R, 20.0 * R, 20.0 * R});
  const double gap = phase * v0 * out.dt;
  BodyInit a;
  if (on_wall) {
    w.walls.push_back({{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
    a.position = {10.0 * R, 10.0 * R, R + gap};
    a.velocity = {0.0, 0.0, -v0};
    add_body(w, ball, rho, a);
  } else {
    a.position = {10.0 * R, 10.0 * R, 10.0 * R + 0.8 * R + 0.5 * gap};
    a.velocity = {0.0, 0.0, -v0 * ms / (m + ms)};
    add_body(w, ball, rho, a);
    BodyInit b;
    b.position = {10.0 * R, 10.0 * R, 10.0 * R - 0.8 * R - 0.5 * gap};
    b.velocity = {0.0, 0.0, v0 * m / (m + ms)};
    add_body(w, small, rho, b);
  }
  Simulation s(std::move(w), ContactLaw{law}, EngineOptions{out.dt, 0.2 * R, {}});
  int steps_in_contact = 0;
  for (int k = 0; k < 100 * steps_per_contact; ++k) {
    s.step();
    const auto n = s.contact_stats().contacts;
    out.max_overlap_m = std::max(out.max_overlap_m, s.contact_stats().max_overlap_m);
    if (n > 0) ++steps_in_contact;
    if (steps_in_contact > 0 && n == 0) break;
  }
  EXPECT_GT(steps_in_contact, 0);
  out.duration_s = steps_in_contact * out.dt;
  const auto& bodies = s.world().bodies;
  out.restitution = (on_wall ? bodies.velocity[0].z : bodies.velocity[0].z - bodies.velocity[1].z) / v0;
  return out;
}

// Hertz (Johnson 1985, §11.4): F = K delta^1.5, K = (4/3) E* sqrt(R*); largest overlap (5 m* v^2 / 4K)^(2/5);
// duration 2 (delta_max / v) * integral_0^1 dx / sqrt(1 - x^2.5) = sqrt(pi) Gamma(7/5) / Gamma(9/10).
double hertz_max_overlap(double e_star, double r_star, double m_star, double v) {
  return std::pow(5.0 * m_star * v * v / (4.0 * (4.0 / 3.0) * e_star * std::sqrt(r_star)), 0.4);
}
double hertz_duration(double e_star, double r_star, double m_star, double v) {
  const double integral = std::sqrt(std::numbers::pi) * std::tgamma(1.4) / std::tgamma(0.9);
  return 2.0 * hertz_max_overlap(e_star, r_star, m_star, v) / v * integral;
}

TEST(HertzImpact, AnElasticImpactLastsAndCompressesAsHertzSays) {
  const double e_star = E / (2.0 * (1.0 - nu * nu));
  const CompositeShape ball = CompositeShape::sphere(R), small = CompositeShape::sphere(0.6 * R);
  const double m = ball.mass(rho), ms = small.mass(rho);
  for (const bool on_wall : {true, false}) {
    for (const double v0 : {0.05, 1.0}) {
      const double m_star = on_wall ? m : m * ms / (m + ms), r_star = on_wall ? R : 0.6 * R / 1.6;
      const Impact i = collide(on_wall, 1.0, v0, 200.0, 0.5);
      const double tc = hertz_duration(e_star, r_star, m_star, v0), dm = hertz_max_overlap(e_star, r_star, m_star, v0);
      std::printf("%s v = %.2f m/s: duration %.4e s (Hertz %.4e), largest overlap %.4e m (Hertz %.4e), e = %.5f\n",
                  on_wall ? "sphere-wall" : "sphere-sphere", v0, i.duration_s, tc, i.max_overlap_m, dm, i.restitution);
      EXPECT_NEAR(i.duration_s, tc, 1.5 * i.dt) << "to a step";
      EXPECT_NEAR(i.max_overlap_m, dm, 2e-3 * dm);
      EXPECT_NEAR(i.restitution, 1.0, 2e-3);
    }
  }
}

TEST(HertzImpact, ReboundsWithTheSetRestitutionAtEveryImpactSpeed) {
  for (const bool on_wall : {true, false}) {
    for (const double e : {0.5, 0.8, 0.95}) {
      for (const double v0 : {0.02, 0.3, 3.0}) {
        double mean = 0.0;
        // One time step for all speeds, as in a run: the contact duration at the fastest impact over 50.
        for (int k = 0; k < 8; ++k) mean += collide(on_wall, e, v0, 50.0, (k + 0.5) / 8.0, 3.0).restitution / 8.0;
        std::printf("%s e = %.2f, v = %.2f m/s, dt = t_c(3 m/s)/50: measured e = %.5f (error %+.2e)\n",
                    on_wall ? "sphere-wall" : "sphere-sphere", e, v0, mean, (mean - e) / e);
        EXPECT_NEAR(mean, e, 0.01 * e) << (on_wall ? "wall" : "sphere") << " v = " << v0;
      }
    }
  }
}

TEST(HertzMindlin, TheNormalForceIsHertzsAndTheTangentialOneIsCappedByCoulomb) {
  const HertzMindlin law(params(0.8));
  const double e_star = E / (2.0 * (1.0 - nu * nu)), r_star = 1.0e-3, m = 1.0e-4, dt = 1.0e-7;
  const Vec3 n{0.0, 0.0, 1.0};
  for (const double overlap : {1e-7, 1e-6, 1e-5}) {
    Vec3 spring{};
    const Vec3 f = law.force(overlap, n, Vec3{}, m, spring, dt, r_star);  // at rest: elastic only
    const double hertz = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(overlap, 1.5);
    EXPECT_NEAR(-f.z, hertz, 1e-13 * hertz) << overlap;
    EXPECT_EQ(f.x, 0.0);
  }
  // Sliding fast along x: the tangential force sits at mu F_n, opposing the slip.
  Vec3 spring{};
  Vec3 f{};
  for (int k = 0; k < 100; ++k) f = law.force(1e-6, n, Vec3{1.0, 0.0, 0.0}, m, spring, dt, r_star);
  EXPECT_NEAR(-f.x, 0.5 * -f.z, 1e-12 * -f.z);
  EXPECT_GT(-f.z, 0.0);
}

TEST(HertzMindlin, ItsDampingIsNotLiggghtsApproximation) {
  // LIGGGHTS' eta = -2 sqrt(5/6) ln e / sqrt(ln^2 e + pi^2), which rebounds away from e with a repulsive force;
  // the law's own eta is found for exactly e (the impacts above). The two differ by more than the tolerance.
  for (const double e : {0.5, 0.8}) {
    const double b = std::log(e) / std::sqrt(std::log(e) * std::log(e) + std::numbers::pi * std::numbers::pi);
    const double liggghts = -2.0 * std::sqrt(5.0 / 6.0) * b;
    std::printf("e = %.2f: eta = %.6f, LIGGGHTS' %.6f\n", e, hertz_damping_coefficient(e), liggghts);
    EXPECT_GT(hertz_damping_coefficient(e), 1.04 * liggghts);
  }
  EXPECT_EQ(hertz_damping_coefficient(1.0), 0.0);
  EXPECT_THROW(hertz_damping_coefficient(0.05), std::invalid_argument);
}

}  // namespace
}  // namespace sheetflow
