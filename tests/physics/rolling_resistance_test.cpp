// Shows the rolling-resistance sensitivity (material.rolling_friction = mu_r; docs/MODEL.md): a sphere on an
// incline stands while tan(theta) < mu_r and otherwise rolls down at (5/7) g (sin theta - mu_r cos theta), the
// closed form of a rolling sphere held back by the capped moment mu_r R F_n; against a wall and against a
// fixed ball so large that it is almost a plane (the ball-pair path, R* = R R_f / (R + R_f)). Without rolling
// resistance the same sphere rolls at (5/7) g sin theta at any angle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "../testing/scene.hpp"
#include "sheetflow/dynamics/time_step.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/checkpoint.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double R = 2.5e-3, rho = 2650.0, kn = 9.0e3, g = 9.81, mu = 0.5;

enum class Floor { wall, big_fixed_ball };
constexpr double kBigRadius = 400.0 * R;  // 1 m: over the 1 mm rolled the slope turns by 1 mrad
// The box is 3.25 of the big ball's diameters wide: the cell list needs three interaction ranges.
constexpr double kSide = 6.5 * kBigRadius;

// A sphere on a floor under gravity tilted by theta towards +x, started at rest at its static overlap.
Simulation sphere_on_incline(Floor floor, double theta, double mu_r) {
  World w = testing::empty_world({0.0, 0.0, -2.1 * kBigRadius}, {kSide, kSide, 10.0 * R},
                                 {g * std::sin(theta), 0.0, -g * std::cos(theta)});
  const CompositeShape sphere = CompositeShape::sphere(R);
  const double m = sphere.mass(rho);
  if (floor == Floor::wall) {
    w.walls.push_back({{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  } else {
    BodyInit f;  // its top at z = 0 under the sphere
    f.position = {0.5 * kSide, 0.5 * kSide, -kBigRadius};
    f.frozen = true;
    add_body(w, CompositeShape::sphere(kBigRadius), rho, f);
  }
  BodyInit init;
  init.position = {0.5 * kSide, 0.5 * kSide, R - m * g * std::cos(theta) / kn};
  add_body(w, sphere, rho, init);
  LinearSpringDashpotParams p;
  p.normal_stiffness = kn;
  p.friction = mu;
  p.rolling_friction = mu_r;
  const double dt = contact_duration(kn, p.restitution, m) / 50.0;
  return Simulation(std::move(w), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{dt, 0.2 * R, {}});
}

// Down-slope acceleration (m/s^2) fitted over [t0, t1] s, and the distance moved in that window (m).
struct Motion {
  double acceleration = 0.0, distance = 0.0;
};

Motion roll(Simulation& s, double t0, double t1) {
  const std::size_t me = s.world().bodies.size() - 1;
  double x0 = 0.0;
  double st = 0, sv = 0, stt = 0, stv = 0, n = 0;
  const double dt = s.options().dt;
  for (int k = 1; k * dt <= t1; ++k) {
    s.step();
    const double t = k * dt;
    if (t < t0) continue;
    if (n == 0) x0 = s.world().bodies.position[me].x;
    const double v = s.world().bodies.velocity[me].x;
    st += t, sv += v, stt += t * t, stv += t * v, n += 1;
  }
  return {(n * stv - st * sv) / (n * stt - st * st), s.world().bodies.position[me].x - x0};
}

double deg(double d) {
  return d * pi / 180.0;
}

TEST(RollingResistance, ASphereOnAnInclineStandsWhileTanThetaIsBelowMuR) {
  for (const Floor floor : {Floor::wall, Floor::big_fixed_ball}) {
    Simulation held = sphere_on_incline(floor, std::atan(0.08), 0.1);
    const Motion m = roll(held, 0.1, 0.3);
    Simulation free = sphere_on_incline(floor, std::atan(0.08), 0.0);
    const Motion rolled = roll(free, 0.1, 0.3);
    std::printf("%s, tan(theta) = 0.08: moved %.2e m from 0.1 to 0.3 s with mu_r = 0.1, %.2e m without\n",
                floor == Floor::wall ? "wall" : "big fixed ball", m.distance, rolled.distance);
    EXPECT_LT(std::abs(m.distance), 1e-5 * R);  // a creep of 1e-5 R = 25 nm in 0.2 s would fail
    EXPECT_GT(rolled.distance, 5.0 * R);
  }
}

TEST(RollingResistance, ASphereOnASteeperInclineRollsAtFiveSeventhsGTimesSinMinusMuRCos) {
  for (const Floor floor : {Floor::wall, Floor::big_fixed_ball}) {
    for (const auto& [theta_deg, mu_r] : {std::pair{12.0, 0.1}, std::pair{20.0, 0.2}, std::pair{20.0, 0.0}}) {
      const double th = deg(theta_deg);
      ASSERT_GT(std::tan(th), mu_r);
      Simulation s = sphere_on_incline(floor, th, mu_r);
      const Motion m = roll(s, 0.01, 0.05);
      // Against the big ball the lever of the moment is R* (slightly below R) and the contact arm too.
      const double expected = 5.0 / 7.0 * g * (std::sin(th) - mu_r * std::cos(th));
      std::printf("%s, theta = %.0f deg, mu_r = %.1f: a = %.5f m/s^2 vs (5/7) g (sin - mu_r cos) = %.5f (%+.2e)\n",
                  floor == Floor::wall ? "wall" : "big fixed ball", theta_deg, mu_r, m.acceleration, expected,
                  m.acceleration / expected - 1.0);
      EXPECT_NEAR(m.acceleration / expected, 1.0, 0.01);
    }
  }
}

TEST(RollingResistance, ARunWithRollingResistanceContinuesFromItsCheckpointBitForBit) {
  Simulation a = sphere_on_incline(Floor::big_fixed_ball, deg(20.0), 0.2);
  a.run_steps(2000);
  const std::string saved = checkpoint_bytes(a, "test");
  Simulation b = sphere_on_incline(Floor::big_fixed_ball, deg(20.0), 0.2);
  restore_checkpoint_bytes(saved, "checkpoint", b);
  a.run_steps(500);
  b.run_steps(500);
  const auto& pa = a.world().bodies;
  const auto& pb = b.world().bodies;
  EXPECT_EQ(pa.position[1].x, pb.position[1].x);
  EXPECT_EQ(pa.angular_momentum[1].y, pb.angular_momentum[1].y);
  EXPECT_EQ(a.neighbours().rolling_moments().size(), 1u);
  EXPECT_EQ(a.neighbours().rolling_moments()[0].y, b.neighbours().rolling_moments()[0].y);
  EXPECT_NE(a.neighbours().rolling_moments()[0].y, 0.0);
}

}  // namespace
}  // namespace sheetflow
