// Shows that a head-on collision rebounds with the set coefficient of restitution (SPEC §3): sphere on a wall,
// sphere on sphere (unequal, both mobile, through the reduced mass) and sphere on a fixed ball, no gravity;
// the discretisation error is first order in dt and shrinks with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../testing/scene.hpp"
#include "sheetflow/dynamics/time_step.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double R = 2.5e-3, rho = 2650.0, kn = 9.0e3, v0 = 1.0;  // m, kg/m^3, N/m, m/s

enum class Target { wall, mobile_sphere, fixed_ball };

struct Impact {
  double restitution = 0.0;
  double max_overlap_ratio = 0.0;
};

// One head-on impact at closing speed v0. `phase` in [0, 1) sets where in a time step the surfaces first
// touch (contacts in a simulation start at arbitrary phases).
Impact collide(Target target, double e, double steps_per_contact, double phase) {
  const CompositeShape ball = CompositeShape::sphere(R);
  const CompositeShape small = CompositeShape::sphere(0.6 * R);
  const double m = ball.mass(rho), ms = small.mass(rho);
  const double m_star = target == Target::mobile_sphere ? m * ms / (m + ms) : m;
  const double dt = contact_duration(kn, e, m_star) / steps_per_contact;
  World w = testing::empty_world({0.0, 0.0, 0.0}, {20.0 * R, 20.0 * R, 20.0 * R});
  BodyInit a;
  a.velocity = {0.0, 0.0, -v0};
  const double gap = phase * v0 * dt;  // surfaces touch after `phase` of the first step
  switch (target) {
    case Target::wall:
      w.walls.push_back({{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
      a.position = {10.0 * R, 10.0 * R, R + gap};
      add_body(w, ball, rho, a);
      break;
    case Target::mobile_sphere: {
      // Closing speed v0 split so that the total momentum is zero.
      a.position = {10.0 * R, 10.0 * R, 10.0 * R + 0.5 * (R + 0.6 * R) + 0.5 * gap};
      a.velocity = {0.0, 0.0, -v0 * ms / (m + ms)};
      add_body(w, ball, rho, a);
      BodyInit b;
      b.position = {10.0 * R, 10.0 * R, 10.0 * R - 0.5 * (R + 0.6 * R) - 0.5 * gap};
      b.velocity = {0.0, 0.0, v0 * m / (m + ms)};
      add_body(w, small, rho, b);
      break;
    }
    case Target::fixed_ball: {
      BodyInit f;
      f.position = {10.0 * R, 10.0 * R, 5.0 * R};
      f.frozen = true;
      add_body(w, ball, rho, f);
      a.position = {10.0 * R, 10.0 * R, 7.0 * R + gap};
      add_body(w, ball, rho, a);
      break;
    }
  }
  LinearSpringDashpotParams p;
  p.normal_stiffness = kn;
  p.restitution = e;
  p.friction = 0.5;
  Simulation s(std::move(w), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{dt, 0.2 * R, {}});
  Impact out;
  bool touched = false;
  for (int k = 0; k < 100 * steps_per_contact; ++k) {
    s.step();
    const auto n = s.contact_stats().contacts;
    out.max_overlap_ratio = std::max(out.max_overlap_ratio, s.contact_stats().max_overlap_ratio);
    if (n > 0) touched = true;
    if (touched && n == 0) break;
  }
  EXPECT_TRUE(touched);
  const auto& b = s.world().bodies;
  const std::size_t ia = target == Target::fixed_ball ? 1 : 0;
  const double closing_after = target == Target::mobile_sphere ? b.velocity[0].z - b.velocity[1].z : b.velocity[ia].z;
  out.restitution = closing_after / v0;
  return out;
}

struct PhaseScan {
  double mean_error = 0.0;   // (mean measured e - e) / e over the entry phases
  double worst_error = 0.0;  // largest |measured e - e| / e
  double overlap = 0.0;
};

PhaseScan scan(Target target, double e, double steps_per_contact) {
  constexpr int phases = 8;
  PhaseScan s;
  for (int k = 0; k < phases; ++k) {
    const Impact i = collide(target, e, steps_per_contact, (k + 0.5) / phases);
    const double err = (i.restitution - e) / e;
    s.mean_error += err / phases;
    s.worst_error = std::max(s.worst_error, std::abs(err));
    s.overlap = std::max(s.overlap, i.max_overlap_ratio);
  }
  return s;
}

const char* name(Target t) {
  return t == Target::wall ? "sphere-wall" : (t == Target::mobile_sphere ? "sphere-sphere" : "sphere-fixed ball");
}

void expect_set_restitution(Target target) {
  for (const double e : {0.5, 0.8, 0.95}) {
    const PhaseScan s = scan(target, e, 50.0);
    std::printf(
        "%s e=%.2f, dt=t_c/50: mean measured e = %.5f (error %+.2e), worst entry phase %.2e, "
        "max overlap %.2f%% of d\n",
        name(target), e, e * (1.0 + s.mean_error), s.mean_error, s.worst_error, 100.0 * s.overlap);
    EXPECT_LT(std::abs(s.mean_error), 0.01) << name(target) << " e=" << e;
  }
}

TEST(SphereOnWall, ReboundsWithTheSetRestitution) {
  expect_set_restitution(Target::wall);
}
TEST(SphereOnSphere, ReboundsWithTheSetRestitution) {
  expect_set_restitution(Target::mobile_sphere);
}
TEST(SphereOnFixedBall, ReboundsWithTheSetRestitution) {
  expect_set_restitution(Target::fixed_ball);
}

TEST(HeadOnImpact, RestitutionErrorShrinksWithTheTimeStep) {
  // The scheme is first order for the dashpot (its force jumps to gamma_n v0 at first touch, resolved to a
  // step, and it sees the half-step velocity): the worst-phase error must fall about in proportion to dt.
  for (const Target target : {Target::wall, Target::mobile_sphere}) {
    for (const double e : {0.5, 0.8, 0.95}) {
      double previous = 0.0;
      for (const double n : {25.0, 50.0, 100.0, 200.0}) {
        const PhaseScan s = scan(target, e, n);
        std::printf("%s e=%.2f dt=t_c/%3.0f: worst-phase error %.2e, mean %+.2e\n", name(target), e, n, s.worst_error,
                    s.mean_error);
        if (previous > 0.0) {
          EXPECT_LT(s.worst_error, previous / 1.6) << name(target) << " e=" << e << " N=" << n;
        }
        previous = s.worst_error;
      }
      EXPECT_LT(previous, 0.005) << "at t_c/200";
    }
  }
}

}  // namespace
}  // namespace sheetflow
