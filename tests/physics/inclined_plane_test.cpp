// Shows friction on an incline (gravity tilted, wall flat; SPEC §3): a frictional sphere rolls without slipping
// at (5/7) g sin(theta) while tan(theta) < (7/2) mu and slides at g (sin - mu cos) with spin-up 5 mu g cos / 2R
// above it; a two-ball body lying down-slope, which cannot roll, sticks below atan(mu) and slides above it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "../testing/scene.hpp"
#include "sheetflow/dynamics/time_step.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double R = 2.5e-3, rho = 2650.0, kn = 9.0e3, g = 9.81;

double deg(double d) {
  return d * pi / 180.0;
}

// Least-squares slope of y(t).
double slope(const std::vector<double>& t, const std::vector<double>& y) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  const double n = static_cast<double>(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    st += t[k];
    sy += y[k];
    stt += t[k] * t[k];
    sty += t[k] * y[k];
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

struct Motion {
  double acceleration = 0.0;          // down-slope, m/s^2 (fit over the window)
  double angular_acceleration = 0.0;  // about +y, rad/s^2
  double final_slip = 0.0;            // v_x - R omega_y at the end, m/s
  double final_speed = 0.0;
  double window_displacement = 0.0;  // down-slope distance covered during the window, m
};

// Body resting on the plane z = 0 under gravity tilted by theta towards +x, started at its static overlap.
// Fits over [t0, t1] after the start-up transient of the tangential springs (~1 ms).
Motion run_on_incline(const CompositeShape& shape, const Quat& q, int balls_on_plane, double theta, double mu,
                      double t0, double t1) {
  World w = testing::empty_world({0.0, 0.0, 0.0}, {20.0 * R, 20.0 * R, 10.0 * R},
                                 {g * std::sin(theta), 0.0, -g * std::cos(theta)});
  w.walls.push_back({{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  const double m = shape.mass(rho);
  BodyInit init;
  init.orientation = q;
  init.position = {10.0 * R, 10.0 * R, shape.r1() - m * g * std::cos(theta) / (balls_on_plane * kn)};
  add_body(w, shape, rho, init);
  LinearSpringDashpotParams p;
  p.normal_stiffness = kn;
  p.restitution = 0.8;
  p.friction = mu;
  const double dt = contact_duration(kn, 0.8, m) / 50.0;
  Simulation s(std::move(w), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{dt, 0.2 * R, {}});
  std::vector<double> ts, vs, ws;
  const Box box = s.world().box;
  Vec3 start{};
  const auto steps = static_cast<int>(t1 / dt);
  for (int k = 1; k <= steps; ++k) {
    s.step();
    const double t = k * dt;
    const auto& b = s.world().bodies;
    if (t >= t0) {
      if (ts.empty()) start = b.position[0];
      ts.push_back(t);
      vs.push_back(b.velocity[0].x);
      ws.push_back(b.angular_velocity[0].y);
    }
  }
  const auto& b = s.world().bodies;
  Motion out;
  out.acceleration = slope(ts, vs);
  out.angular_acceleration = slope(ts, ws);
  out.final_slip = b.velocity[0].x - R * b.angular_velocity[0].y;
  out.final_speed = norm(b.velocity[0]);
  out.window_displacement = box.minimum_image(b.position[0] - start).x;
  EXPECT_EQ(s.contact_stats().wall_contacts, static_cast<std::uint64_t>(balls_on_plane));
  return out;
}

Motion sphere_on_incline(double theta_deg, double mu) {
  return run_on_incline(CompositeShape::sphere(R), Quat{}, 1, deg(theta_deg), mu, 0.02, 0.08);
}

TEST(SphereOnIncline, RollsWithoutSlippingAtFiveSeventhsGSinTheta) {
  for (const auto& [theta, mu] : {std::pair{20.0, 0.5}, std::pair{32.0, 0.2}}) {
    ASSERT_LT(std::tan(deg(theta)), 3.5 * mu);
    const Motion m = sphere_on_incline(theta, mu);
    const double expected = 5.0 / 7.0 * g * std::sin(deg(theta));
    std::printf(
        "sphere, theta=%.0f deg, mu=%.1f (rolling): a = %.5f m/s^2 vs (5/7) g sin = %.5f (%+.2e); "
        "alpha R / a = %.5f; slip %.1e m/s at %.3f m/s\n",
        theta, mu, m.acceleration, expected, m.acceleration / expected - 1.0,
        m.angular_acceleration * R / m.acceleration, m.final_slip, m.final_speed);
    EXPECT_NEAR(m.acceleration / expected, 1.0, 0.01);
    EXPECT_NEAR(m.angular_acceleration * R / m.acceleration, 1.0, 0.01);  // omega R = v throughout
    EXPECT_LT(std::abs(m.final_slip), 1e-3 * m.final_speed);
  }
}

TEST(SphereOnIncline, SlidesAboveTanThetaEqualsSevenHalvesMu) {
  for (const auto& [theta, mu] : {std::pair{30.0, 0.1}, std::pair{38.0, 0.2}}) {
    ASSERT_GT(std::tan(deg(theta)), 3.5 * mu);
    const Motion m = sphere_on_incline(theta, mu);
    const double th = deg(theta);
    const double expected_a = g * (std::sin(th) - mu * std::cos(th));
    const double expected_alpha = 5.0 * mu * g * std::cos(th) / (2.0 * R);
    std::printf(
        "sphere, theta=%.0f deg, mu=%.1f (sliding): a = %.5f vs g(sin - mu cos) = %.5f (%+.2e); "
        "alpha = %.2f vs 5 mu g cos / 2R = %.2f (%+.2e); slip %.3f m/s\n",
        theta, mu, m.acceleration, expected_a, m.acceleration / expected_a - 1.0, m.angular_acceleration,
        expected_alpha, m.angular_acceleration / expected_alpha - 1.0, m.final_slip);
    EXPECT_NEAR(m.acceleration / expected_a, 1.0, 0.01);
    EXPECT_NEAR(m.angular_acceleration / expected_alpha, 1.0, 0.01);
    EXPECT_GT(m.final_slip, 0.05);
  }
}

// Equal-ball composite (R2 = R1, gamma2 = 3 pi / 4) lying with its axis down-slope (body z -> world x): it
// touches the plane with both balls, so rolling down-slope would lift one of them.
Motion lying_body_on_incline(double theta_deg, double mu) {
  const CompositeShape shape(R, R, 0.75 * pi);
  return run_on_incline(shape, axis_angle({0.0, 1.0, 0.0}, 0.5 * pi), 2, deg(theta_deg), mu, 0.03, 0.13);
}

TEST(TwoBallBodyOnIncline, SticksBelowTheFrictionAngle) {
  const double mu = 0.5;  // friction angle 26.57 deg
  for (const double theta : {10.0, 24.0}) {
    const Motion m = lying_body_on_incline(theta, mu);
    std::printf("lying two-ball body, theta=%.0f deg < atan(mu)=%.2f: moved %.2e m in 0.1 s, speed %.1e m/s\n", theta,
                std::atan(mu) * 180.0 / pi, m.window_displacement, m.final_speed);
    // Sliding at even 1 % of g would cover 5e-5 m in the window; the springs' elastic give is ~1e-7 m.
    EXPECT_LT(std::abs(m.window_displacement), 1e-6);
    EXPECT_LT(m.final_speed, 1e-5);
  }
}

TEST(TwoBallBodyOnIncline, SlidesAboveTheFrictionAngleAtGSinMinusMuCos) {
  const double mu = 0.5;
  for (const double theta : {29.0, 40.0}) {
    const Motion m = lying_body_on_incline(theta, mu);
    const double th = deg(theta);
    const double expected = g * (std::sin(th) - mu * std::cos(th));
    std::printf(
        "lying two-ball body, theta=%.0f deg > atan(mu): a = %.5f vs g(sin - mu cos) = %.5f (%+.2e), "
        "alpha = %.1e rad/s^2\n",
        theta, m.acceleration, expected, m.acceleration / expected - 1.0, m.angular_acceleration);
    EXPECT_NEAR(m.acceleration / expected, 1.0, 0.01);
    EXPECT_LT(std::abs(m.angular_acceleration) * R, 1e-3 * expected);  // slides without turning
  }
}

}  // namespace
}  // namespace sheetflow
