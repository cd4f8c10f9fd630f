// Shows that the velocity-Verlet + NO_SQUISH integrator moves rigid bodies as Newton and Euler say (SPEC §2):
// the torque-free symmetric top follows its closed form (exactly on drift's symmetric-top path, to second
// order by the general splitting), an asymmetric top follows Euler's
// equations, energy and angular momentum are conserved, the map is time-reversible and free flight is exact.
#include "sheetflow/dynamics/rigid_body_integrator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "../testing/scene.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

using testing::beach_sand;
using testing::empty_world;

constexpr double pi = std::numbers::pi;

// A lone torque-free body (no gravity, no walls, no neighbours) in a box far larger than itself.
World lone_body_world(const CompositeShape& shape, const Quat& q, const Vec3& omega_world, const Vec3& v = {},
                      const Vec3& gravity = {}) {
  World w = empty_world({-50.0, -50.0, -50.0}, {50.0, 50.0, 50.0}, gravity);
  BodyInit init;
  init.orientation = q;
  init.angular_velocity = omega_world;
  init.velocity = v;
  add_body(w, shape, 1.0, init);
  return w;
}

Simulation make_sim(World w, double dt) {
  return Simulation(std::move(w), ContactLaw{LinearSpringDashpot{LinearSpringDashpotParams{}}},
                    EngineOptions{dt, 0.1, {}});
}

Vec3 body_omega(const Simulation& s) {
  const auto& b = s.world().bodies;
  return hadamard(b.inv_inertia[0], b.body_frame_angular_momentum(0));
}
Vec3 world_angular_momentum(const Simulation& s) { return s.world().bodies.world_frame_angular_momentum(0); }
double rotational_energy(const Simulation& s) {
  return s.energies().rotational;
}

// Largest deviation of the body-frame (omega1, omega2) from the closed-form precession
// omega_perp(t) = A (cos(Omega t + phi0), sin(Omega t + phi0)), Omega = omega3 (I3 - I1) / I1, relative to A.
struct TopRun {
  double max_precession_error = 0.0;
  double max_energy_error = 0.0;
  double max_momentum_error = 0.0;
  double max_quat_norm_error = 0.0;
  double max_omega3_error = 0.0;
  double periods = 0.0;
};

// The top is stepped by the engine (drift's closed-form path for I1 = I2), or, with `splitting`, by the
// general path's NO_SQUISH splitting alone (torque-free: a step is then one free rotation by dt).
TopRun run_symmetric_top(double dt, int steps, bool splitting = false) {
  const CompositeShape shape = beach_sand(1.0);  // I'1 = 2.183263, I'3 = 1.715950 at density 1 (SPEC §1 table)
  std::mt19937_64 rng(7);
  const Quat q0 = testing::random_orientation(rng);
  const Vec3 omega_body0{1.0, 0.0, 5.0};  // rad/s
  Simulation s = make_sim(lone_body_world(shape, q0, rotate(q0, omega_body0)), dt);
  const Vec3 inertia = shape.inertia_cm(1.0);
  EXPECT_DOUBLE_EQ(inertia.x, inertia.y);
  const double big_omega = omega_body0.z * (inertia.z - inertia.x) / inertia.x;
  const double amplitude = std::hypot(omega_body0.x, omega_body0.y);
  const Vec3 inv_i = s.world().bodies.inv_inertia[0];
  Quat q = s.world().bodies.orientation[0];
  Vec3 l = s.world().bodies.body_frame_angular_momentum(0);
  const auto energy = [&] { return 0.5 * dot(l, hadamard(inv_i, l)); };
  const double e0 = energy();
  const Vec3 l0 = rotate(q, l);

  TopRun r;
  for (int k = 1; k <= steps; ++k) {
    if (splitting) {
      split_free_rotation_step(q, l, inv_i, dt);
    } else {
      s.step();
      q = s.world().bodies.orientation[0];
      l = s.world().bodies.body_frame_angular_momentum(0);
    }
    const double t = k * dt;
    const Vec3 w = hadamard(inv_i, l);
    const double ex = w.x - amplitude * std::cos(big_omega * t), ey = w.y - amplitude * std::sin(big_omega * t);
    r.max_precession_error = std::max(r.max_precession_error, std::hypot(ex, ey) / amplitude);
    r.max_omega3_error = std::max(r.max_omega3_error, std::abs(w.z - omega_body0.z) / omega_body0.z);
    r.max_energy_error = std::max(r.max_energy_error, std::abs(energy() - e0) / e0);
    r.max_momentum_error = std::max(r.max_momentum_error, norm(rotate(q, l) - l0) / norm(l0));
    r.max_quat_norm_error = std::max(r.max_quat_norm_error, std::abs(norm(q) - 1.0));
  }
  r.periods = std::abs(big_omega) * steps * dt / (2.0 * pi);
  return r;
}

TEST(TorqueFreeSymmetricTop, BodyFrameOmegaPrecessesAtTheClosedFormRateToRoundOff) {
  // 1e5 steps of 1 ms: 100 s, 17 precession periods, 80 spin turns at omega3 = 5 rad/s. The drift of a
  // symmetric top is its closed-form flow, so nothing but round-off separates it from the closed form.
  const TopRun r = run_symmetric_top(1.0e-3, 100000);
  std::printf(
      "symmetric top: %.1f precession periods, max |omega_perp - closed form| / A = %.3e, "
      "omega3 drift %.1e, energy %.1e, |L| %.1e, |q|-1 %.1e\n",
      r.periods, r.max_precession_error, r.max_omega3_error, r.max_energy_error, r.max_momentum_error,
      r.max_quat_norm_error);
  EXPECT_GT(r.periods, 15.0);
  // A second-order splitting at omega dt = 5e-3 is off by ~2e-4 here (the test below); round-off over 1e5
  // steps of 107 rad of precession is ~1e-11.
  EXPECT_LT(r.max_precession_error, 1.0e-9);
  EXPECT_LT(r.max_omega3_error, 1.0e-12);
  EXPECT_LT(r.max_energy_error, 1.0e-12);
  EXPECT_LT(r.max_momentum_error, 1.0e-12);
  EXPECT_LT(r.max_quat_norm_error, 1.0e-12);
}

TEST(TorqueFreeSymmetricTop, OrientationFollowsTheClosedFormFlow) {
  // R(t) = R_L(t) R0 R3(t): a turn about the fixed world L by |L| t / I1 after the start, and a turn about the
  // body axis by Omega t before it (Goldstein §5.6), here from quaternion products written in the test.
  const CompositeShape shape = beach_sand(1.0);
  std::mt19937_64 rng(9);
  const Quat q0 = testing::random_orientation(rng);
  const Vec3 omega_body0{0.7, -0.4, 3.0};  // rad/s
  // dt = 1 ms: turns of ~2e-3 rad per step, by series; 50 ms: ~0.1 rad, beyond them (sqrt and libm).
  for (const double dt : {1.0e-3, 5.0e-2}) {
    Simulation s = make_sim(lone_body_world(shape, q0, rotate(q0, omega_body0)), dt);
    const Vec3 inertia = shape.inertia_cm(1.0);
    const Vec3 l_world = rotate(q0, hadamard(inertia, omega_body0));
    // The body turns about its axis at L3 (1/I3 - 1/I1) = omega3 (I1 - I3) / I1, the opposite of the rate at
    // which L (and omega) precess about that axis in the body frame.
    const double spin_rate = omega_body0.z * (inertia.x - inertia.z) / inertia.x;
    const int steps = static_cast<int>(std::lround(30.0 / dt));  // 30 s: 3.8 turns about the axis, 26 about L
    s.run_steps(steps);
    const double t = steps * dt;
    const Quat expected = axis_angle(l_world / norm(l_world), norm(l_world) / inertia.x * t) * q0 *
                          axis_angle({0.0, 0.0, 1.0}, spin_rate * t);
    const Quat& q = s.world().bodies.orientation[0];
    const double sign = q.w * expected.w >= 0.0 ? 1.0 : -1.0;
    const double dq = std::hypot(std::hypot(q.w - sign * expected.w, q.x - sign * expected.x),
                                 std::hypot(q.y - sign * expected.y, q.z - sign * expected.z));
    std::printf("symmetric top after %g s at dt = %g s: |q - closed form| = %.2e\n", t, dt, dq);
    EXPECT_LT(dq, 1.0e-10) << "dt " << dt;
  }
}

TEST(TorqueFreeSymmetricTop, TheGeneralSplittingPrecessesWithASecondOrderError) {
  // The general path (any inertia) on the same top: bounded O((omega dt)^2) energy and omega3 errors, and a
  // phase error that falls by 4 when dt halves over the same 20 s (2nd order), not by 2.
  const TopRun coarse = run_symmetric_top(4.0e-3, 5000, true);
  const TopRun fine = run_symmetric_top(2.0e-3, 10000, true);
  const double ratio = coarse.max_precession_error / fine.max_precession_error;
  std::printf("splitting: precession error dt=4ms %.3e, dt=2ms %.3e, ratio %.3f; energy %.1e, omega3 %.1e\n",
              coarse.max_precession_error, fine.max_precession_error, ratio, fine.max_energy_error,
              fine.max_omega3_error);
  EXPECT_GT(ratio, 3.5);
  EXPECT_LT(ratio, 4.5);
  // omega dt = 1e-2: phase error C Omega t (omega dt)^2 with C of order 0.1; a wrong sub-rotation is off by O(1).
  EXPECT_LT(fine.max_precession_error, 1.0e-3);
  EXPECT_LT(fine.max_energy_error, 1.0e-4);
  EXPECT_GT(fine.max_energy_error, 1.0e-9);  // and it is the splitting that ran, not the closed form
  EXPECT_LT(fine.max_momentum_error, 1.0e-12);
  EXPECT_LT(fine.max_quat_norm_error, 1.0e-12);
}

// Reference: Euler's equations I1 w1' = (I2 - I3) w2 w3 (and cyclic) in the body frame, by classical RK4 at a
// ten times smaller step.
Vec3 euler_rhs(const Vec3& inertia, const Vec3& w) {
  return {(inertia.y - inertia.z) * w.y * w.z / inertia.x, (inertia.z - inertia.x) * w.z * w.x / inertia.y,
          (inertia.x - inertia.y) * w.x * w.y / inertia.z};
}
Vec3 rk4_euler(const Vec3& inertia, Vec3 w, double t, int steps) {
  const double h = t / steps;
  for (int k = 0; k < steps; ++k) {
    const Vec3 k1 = euler_rhs(inertia, w);
    const Vec3 k2 = euler_rhs(inertia, w + 0.5 * h * k1);
    const Vec3 k3 = euler_rhs(inertia, w + 0.5 * h * k2);
    const Vec3 k4 = euler_rhs(inertia, w + h * k3);
    w += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return w;
}

// A body with I1 < I2 < I3: the engine's shapes are all symmetric tops, so the test sets the principal
// moments directly; the integrator must not care.
World asymmetric_top_world(const Vec3& inertia, const Quat& q, const Vec3& omega_body, const Vec3& v = {},
                           const Vec3& gravity = {}) {
  World w = lone_body_world(CompositeShape::sphere(1.0), q, {}, v, gravity);
  w.bodies.inv_inertia[0] = {1.0 / inertia.x, 1.0 / inertia.y, 1.0 / inertia.z};
  w.bodies.angular_momentum[0] = hadamard(inertia, omega_body);
  return w;
}

TEST(TorqueFreeAsymmetricTop, FollowsEulersEquationsAndConservesEnergyAndAngularMomentum) {
  const Vec3 inertia{1.0, 2.0, 3.0};  // kg m^2
  const Vec3 omega0{1.0, 0.5, 2.0};   // rad/s, body frame: tumbling about all three axes
  std::mt19937_64 rng(11);
  const double dt = 1.0e-3;
  const int steps = 100000;
  Simulation s = make_sim(asymmetric_top_world(inertia, testing::random_orientation(rng), omega0), dt);
  const double e0 = rotational_energy(s);
  const Vec3 l0 = world_angular_momentum(s);
  double max_e = 0.0, max_l = 0.0, max_w = 0.0;
  Vec3 reference = omega0;
  for (int k = 1; k <= steps; ++k) {
    s.step();
    max_e = std::max(max_e, std::abs(rotational_energy(s) - e0) / e0);
    max_l = std::max(max_l, norm(world_angular_momentum(s) - l0) / norm(l0));
    if (k % 1000 == 0) {  // compare with RK4 (step 1e-4 s) every second
      reference = rk4_euler(inertia, reference, 1000 * dt, 10000);
      max_w = std::max(max_w, norm(body_omega(s) - reference) / norm(omega0));
    }
  }
  std::printf("asymmetric top over %g s: max |omega - RK4| / |omega0| = %.3e, energy %.1e, L %.1e\n", steps * dt, max_w,
              max_e, max_l);
  // The phase error grows like |omega| t (omega dt)^2 ~ 1e-3 at most over 100 s (2e-5 measured).
  EXPECT_LT(max_w, 1.0e-3);
  EXPECT_LT(max_e, 1.0e-5);  // bounded O((omega dt)^2) fluctuation, no drift
  EXPECT_LT(max_l, 1.0e-12);
}

TEST(RigidBodyIntegrator, IsTimeReversible) {
  // A tumbling asymmetric body thrown under gravity: integrate N steps, negate v and L, integrate N steps.
  const Vec3 inertia{1.0, 2.0, 3.0};
  std::mt19937_64 rng(3);
  const Quat q0 = testing::random_orientation(rng);
  const Vec3 x0_init{1.0, -2.0, 0.5};
  World w = asymmetric_top_world(inertia, q0, {1.0, 0.5, 2.0}, {3.0, -1.0, 8.0}, {0.5, 0.0, -9.81});
  w.box.lo = {-10.0, -10.0, -10.0};  // the flight wraps through the periodic x and y several times
  w.box.hi = {10.0, 10.0, 10.0};
  w.bodies.position[0] = x0_init;
  Simulation s(std::move(w), ContactLaw{LinearSpringDashpot{LinearSpringDashpotParams{}}},
               EngineOptions{1.0e-3, 1.0, {}});
  const Vec3 x0 = s.world().bodies.position[0];
  const Quat start_q = s.world().bodies.orientation[0];
  const int n = 20000;
  s.run_steps(n);
  auto& b = s.world().bodies;
  const double travelled = norm(s.world().box.minimum_image(b.position[0] - x0));
  b.velocity[0] = -b.velocity[0];
  b.angular_momentum[0] = -b.angular_momentum[0];
  s.refresh_forces();
  s.run_steps(n);
  const double dx = norm(b.position[0] - x0);
  const Quat& q = b.orientation[0];
  const double dq =
      std::hypot(std::hypot(q.w - start_q.w, q.x - start_q.x), std::hypot(q.y - start_q.y, q.z - start_q.z));
  std::printf("reversibility after 2 x %d steps (%.1f m away at the turn): |dx| = %.2e m, |dq| = %.2e\n", n, travelled,
              dx, dq);
  EXPECT_GT(travelled, 10.0);
  EXPECT_LT(dx, 1.0e-10);
  EXPECT_LT(dq, 1.0e-10);
}

TEST(RigidBodyIntegrator, IsTimeReversibleThroughElasticContacts) {
  // A composite and a sphere bouncing on a floor and off each other (e = 1, mu = 0: forces depend on
  // positions only, so the discrete map is reversible; round-off grows through the collisions).
  const double r = 0.01;
  World w = empty_world({0.0, 0.0, 0.0}, {0.2, 0.2, 0.2}, {0.0, 0.0, -9.81});
  w.walls.push_back({{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  std::mt19937_64 rng(5);
  BodyInit a;
  a.position = {0.08, 0.1, 0.03};
  a.orientation = testing::random_orientation(rng);
  a.velocity = {0.2, 0.0, 0.0};
  a.angular_velocity = {1.0, -2.0, 0.5};
  add_body(w, beach_sand(r), 2650.0, a);
  BodyInit c;
  c.position = {0.125, 0.1025, 0.02};
  c.velocity = {-0.1, 0.0, -0.2};
  add_body(w, CompositeShape::sphere(r), 2650.0, c);
  LinearSpringDashpotParams p;
  p.normal_stiffness = 1.0e4;
  p.restitution = 1.0;
  p.friction = 0.0;
  const double dt = 1.0e-5;
  Simulation s(std::move(w), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{dt, 0.002, {}});
  const auto x0 = s.world().bodies.position;
  const auto q0 = s.world().bodies.orientation;
  const int n = 40000;
  std::uint64_t contact_steps = 0;
  for (int k = 0; k < n; ++k) {
    s.step();
    contact_steps += s.contact_stats().contacts > 0 ? 1 : 0;
  }
  auto& b = s.world().bodies;
  for (std::size_t i = 0; i < b.size(); ++i) {
    b.velocity[i] = -b.velocity[i];
    b.angular_momentum[i] = -b.angular_momentum[i];
  }
  s.refresh_forces();
  s.run_steps(n);
  double dx = 0.0, dq = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    dx = std::max(dx, norm(b.position[i] - x0[i]));
    const Quat& q = b.orientation[i];
    dq = std::max(
        dq, std::abs(q.w - q0[i].w) + std::abs(q.x - q0[i].x) + std::abs(q.y - q0[i].y) + std::abs(q.z - q0[i].z));
  }
  std::printf("reversibility through contacts (%llu of %d steps in contact): |dx| = %.2e m, |dq| = %.2e\n",
              static_cast<unsigned long long>(contact_steps), n, dx, dq);
  EXPECT_GT(contact_steps, 100u);
  EXPECT_LT(dx, 1.0e-9 * r / 0.01);
  EXPECT_LT(dq, 1.0e-7);
}

TEST(FreeFlight, FollowsTheParabolaExactly) {
  // Velocity Verlet is exact for a constant force: x = x0 + v0 t + g t^2 / 2 to round-off, for any dt,
  // here with a tilted gravity and a flight that wraps through the periodic box several times.
  const Vec3 g{1.2, 0.5, -9.7};
  const Vec3 x0{0.3, 0.7, 10.0}, v0{3.0, -2.0, 5.0};
  World w = empty_world({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, g);  // z is not periodic: the flight may leave it
  BodyInit init;
  init.position = x0;
  init.velocity = v0;
  add_body(w, CompositeShape::sphere(0.01), 2650.0, init);
  const double dt = 1.0e-4;
  Simulation s(std::move(w), ContactLaw{LinearSpringDashpot{LinearSpringDashpotParams{}}}, EngineOptions{dt, 0.01, {}});
  double max_dx = 0.0, max_dv = 0.0;
  for (int k = 1; k <= 10000; ++k) {
    s.step();
    const double t = k * dt;
    const Vec3 x = x0 + v0 * t + 0.5 * t * t * g;
    const Vec3 v = v0 + t * g;
    const auto& b = s.world().bodies;
    max_dx = std::max(max_dx, norm(s.world().box.minimum_image(b.position[0] - x)));
    max_dv = std::max(max_dv, norm(b.velocity[0] - v));
  }
  std::printf("free flight over 1 s: max |x - parabola| = %.2e m, max |v - v0 - g t| = %.2e m/s\n", max_dx, max_dv);
  // An O(dt) scheme would be off by ~ g dt t = 1e-3.
  EXPECT_LT(max_dx, 1.0e-11);
  EXPECT_LT(max_dv, 1.0e-11);
}

TEST(RigidBodyIntegrator, SubRotationIsExactAndKeepsTheWorldAngularMomentum) {
  // rotate_about_principal_axis turns the body by phi = L_k / I_k tau about body axis k.
  const Vec3 inv_inertia{1.0, 0.5, 0.25};
  for (int k = 0; k < 3; ++k) {
    Quat q = normalized(Quat{0.9, 0.1, -0.3, 0.2});
    Vec3 l{0.4, -1.2, 2.0};
    const Vec3 l_world = rotate(q, l);
    const Quat q_before = q;
    const double tau = 0.37;
    const double phi = l[k] * inv_inertia[k] * tau;
    rotate_about_principal_axis(q, l, inv_inertia, k, tau);
    Vec3 axis{};
    axis[k] = 1.0;
    const Quat expected = q_before * axis_angle(axis, phi);
    EXPECT_NEAR(q.w, expected.w, 1e-15);
    EXPECT_NEAR(q.x, expected.x, 1e-15);
    EXPECT_NEAR(q.y, expected.y, 1e-15);
    EXPECT_NEAR(q.z, expected.z, 1e-15);
    EXPECT_LT(norm(rotate(q, l) - l_world), 1e-14);
  }
}

TEST(RigidBodyIntegrator, SubRotationsOfStepSizedAnglesAgreeWithLibmToRoundOff) {
  // The turn uses a Taylor series below 0.05 rad and libm above: tiny and step-sized angles, and both sides
  // of the split, must give the rotation libm gives.
  const Vec3 inv_inertia{1.0, 0.5, 0.25};
  for (const double half_angle : {1e-9, 3e-6, 9.9e-4, 1.01e-3, 0.02, 0.0499, 0.0501, 0.3}) {
    for (int k = 0; k < 3; ++k) {
      Quat q = normalized(Quat{0.9, 0.1, -0.3, 0.2});
      Vec3 l{0.4, -1.2, 2.0};
      const double tau = 2.0 * half_angle / (l[k] * inv_inertia[k]);
      Vec3 axis{};
      axis[k] = 1.0;
      const Quat expected = q * Quat{std::cos(half_angle), axis.x * std::sin(half_angle), axis.y * std::sin(half_angle),
                                     axis.z * std::sin(half_angle)};
      const double c = std::cos(2.0 * half_angle), s = std::sin(2.0 * half_angle);
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const double li = c * l[i] + s * l[j], lj = -s * l[i] + c * l[j];
      rotate_about_principal_axis(q, l, inv_inertia, k, tau);
      EXPECT_NEAR(q.w, expected.w, 4e-16) << half_angle;
      EXPECT_NEAR(q.x, expected.x, 4e-16) << half_angle;
      EXPECT_NEAR(q.y, expected.y, 4e-16) << half_angle;
      EXPECT_NEAR(q.z, expected.z, 4e-16) << half_angle;
      EXPECT_NEAR(l[i], li, 1e-15) << half_angle;
      EXPECT_NEAR(l[j], lj, 1e-15) << half_angle;
    }
  }
}

TEST(RigidBodyIntegrator, OneStepOfAFreeSphereTurnsItAsLibmDoesOnBothSidesOfTheSeriesLimit) {
  // A sphere's turn by |omega| dt comes from series in (|omega| dt / 2)^2 below a half-angle of 0.05 rad and from
  // a square root and libm above.
  const Quat q0 = normalized(Quat{0.7, -0.2, 0.5, 0.1});
  const Vec3 omega{0.3, -0.12, 0.45};  // rad/s, world frame
  for (const double half_angle : {1e-9, 3e-6, 9.9e-4, 1.01e-3, 0.02, 0.0499, 0.0501, 0.3}) {
    const double dt = 2.0 * half_angle / norm(omega);
    Simulation s = make_sim(lone_body_world(CompositeShape::sphere(1.0), q0, omega), dt);
    s.step();
    const Quat expected = axis_angle(omega / norm(omega), 2.0 * half_angle) * q0;
    const Quat& q = s.world().bodies.orientation[0];
    EXPECT_NEAR(q.w, expected.w, 1e-15) << half_angle;
    EXPECT_NEAR(q.x, expected.x, 1e-15) << half_angle;
    EXPECT_NEAR(q.y, expected.y, 1e-15) << half_angle;
    EXPECT_NEAR(q.z, expected.z, 1e-15) << half_angle;
  }
}

TEST(RigidBodyIntegrator, AFreeSphereTurnsAboutItsAngularVelocityByOmegaTimesT) {
  // Isotropic inertia: the exact free rotation, no splitting; the angular momentum (carried in the world frame)
  // stays put.
  const Quat q0 = normalized(Quat{0.7, -0.2, 0.5, 0.1});
  // A 1 m sphere in the 100 m box (a millimetre grain there would need a vast cell grid); the same angle
  // per step, |omega| dt / 2 = 2.8e-4 rad, as a DEM grain spinning at 560 rad/s with dt = 1 us.
  const Vec3 omega{0.3, -0.12, 0.45};  // rad/s, world frame
  const double dt = 1.0e-3;            // s
  Simulation s = make_sim(lone_body_world(CompositeShape::sphere(1.0), q0, omega), dt);
  const Vec3 l_body0 = s.world().bodies.angular_momentum[0];
  const int steps = 20000;  // 11 rad in all
  s.run_steps(steps);
  const double angle = norm(omega) * steps * dt;
  const Quat expected = axis_angle(omega / norm(omega), angle) * q0;
  const Quat& q = s.world().bodies.orientation[0];
  const double sign = q.w * expected.w >= 0.0 ? 1.0 : -1.0;
  EXPECT_NEAR(q.w, sign * expected.w, 1e-12);
  EXPECT_NEAR(q.x, sign * expected.x, 1e-12);
  EXPECT_NEAR(q.y, sign * expected.y, 1e-12);
  EXPECT_NEAR(q.z, sign * expected.z, 1e-12);
  EXPECT_EQ(s.world().bodies.angular_momentum[0], l_body0);
  EXPECT_LT(norm(s.world().bodies.angular_velocity[0] - omega), 1e-12 * norm(omega));
}

TEST(RigidBodyIntegrator, ABedOfSpheresAndGrainsDriftsEachAsItsClosedFormSays) {
  // 45 spheres (more than one batch of the drift's rows, not a multiple of the vector width), four of them
  // turning beyond the series' range, among composites (which break the spheres' batches and go their own way)
  // and a frozen body: one drift turns each sphere about its L by |L| dt / I, keeps L, sets omega = L / I and
  // puts its ball at its new centre; the composites' balls follow their axis; the frozen body does not move.
  World w = empty_world({-50.0, -50.0, -50.0}, {50.0, 50.0, 50.0}, {});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double dt = 1.0e-3;  // s
  std::vector<bool> composite;
  for (int k = 0; k < 52; ++k) {
    BodyInit init;
    init.position = {2.5 * k - 60.0, 0.5 * u(rng), 0.5 * u(rng)};  // the first ones wrap across x = -50
    init.velocity = {u(rng), u(rng), u(rng)};
    init.orientation = testing::random_orientation(rng);
    // |omega| dt / 2 = 2e-4 … 1.7e-3 rad; four spheres at 0.06–0.14 rad, beyond the series (0.05).
    const double spin = k % 13 == 6 ? 120.0 + 50.0 * (k / 13) : 0.4 + 3.0 * std::abs(u(rng));  // rad/s
    const Vec3 axis{u(rng), u(rng), u(rng)};
    init.angular_velocity = (spin / norm(axis)) * axis;
    init.frozen = k == 30;
    composite.push_back(k % 9 == 4);
    add_body(w, composite.back() ? beach_sand(0.5) : CompositeShape::sphere(0.5), 1.0, init);
  }
  const World before = w;
  drift_range(w, dt, 0, w.bodies.size());
  const auto& b = w.bodies;
  int spheres = 0, fast = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto& b0 = before.bodies;
    if (b0.frozen(i)) {
      EXPECT_EQ(b.position[i], b0.position[i]);
      EXPECT_EQ(b.orientation[i], b0.orientation[i]);
      continue;
    }
    EXPECT_EQ(b.position[i], w.box.wrap(b0.position[i] + b0.velocity[i] * dt)) << "body " << i;
    EXPECT_EQ(b.angular_momentum[i], b0.angular_momentum[i]) << "body " << i;  // world frame: the free turn keeps it
    EXPECT_EQ(b.axis[i], body_z_axis(b.orientation[i])) << "body " << i;
    EXPECT_NEAR(norm(b.orientation[i]), 1.0, 1e-15) << "body " << i;
    const std::uint32_t first = b.first_ball[i];
    if (composite[i]) {
      for (std::uint32_t k = first; k < first + b.ball_count[i]; ++k)
        EXPECT_LT(norm(w.balls.position[k] - (b.position[i] + rotate(b.orientation[i], w.balls.offset[k]))), 1e-15)
            << "ball " << k;
      continue;
    }
    ++spheres;
    const Vec3 l = b0.angular_momentum[i];
    const double ia = b0.inv_inertia[i].x;
    fast += 0.5 * norm(l) * ia * dt > 0.05;
    EXPECT_EQ(b.angular_velocity[i], ia * l) << "sphere " << i;
    EXPECT_EQ(w.balls.position[first], b.position[i]) << "sphere " << i;
    const Quat expected = axis_angle(l / norm(l), norm(l) * ia * dt) * b0.orientation[i];
    EXPECT_NEAR(b.orientation[i].w, expected.w, 1e-15) << "sphere " << i;
    EXPECT_NEAR(b.orientation[i].x, expected.x, 1e-15) << "sphere " << i;
    EXPECT_NEAR(b.orientation[i].y, expected.y, 1e-15) << "sphere " << i;
    EXPECT_NEAR(b.orientation[i].z, expected.z, 1e-15) << "sphere " << i;
  }
  EXPECT_EQ(spheres, 45);
  EXPECT_EQ(fast, 4) << "spheres turning beyond the series";
}

}  // namespace
}  // namespace sheetflow
