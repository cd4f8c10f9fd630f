// Shows the sliding/sticking transition of an oblique sphere-wall impact (SPEC §3, Cundall-Strack friction):
// at large tangential-to-normal speed ratio the contact slides throughout and Coulomb's law fixes the loss,
// dv_t = mu (1 + e) v_n and d(omega) = 5 dv_t / 2R; at small ratio the contact sticks and the slip velocity
// reverses as the closed-form damped tangential spring says; d(omega) = 5 dv_t / 2R at every angle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "../testing/scene.hpp"
#include "sheetflow/dynamics/time_step.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double R = 2.5e-3, rho = 2650.0, e = 0.8, mu = 0.3, vn = 0.5;  // m, kg/m^3, -, -, m/s
// Normal stiffness: 9e4 N/m keeps the overlap below 0.5 % of d; the sticking limit is compared at 9e6 N/m
// (0.05 %), where the contact arm R - delta/2 and the contact's mass ratio are R and 2/7 to 1e-3.
constexpr double kn_default = 9.0e4, kn_stiff = 9.0e6;

struct Rebound {
  double dvt = 0.0;         // loss of tangential CM velocity, m/s
  double domega = 0.0;      // gain of spin about +y (rolling sense), rad/s
  double normal_e = 0.0;    // measured normal restitution
  double slip_ratio = 0.0;  // beta_t = -u'/u, u = v_x - R omega_y the contact-point slip velocity
};

// Sphere hitting the plane z = 0 with velocity (psi v_n, 0, -v_n), no spin, no gravity.
Rebound impact(double psi, double kn = kn_default, double steps_per_contact = 100.0) {
  World w = testing::empty_world({0.0, 0.0, 0.0}, {40.0 * R, 10.0 * R, 10.0 * R});
  w.walls.push_back({{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  const CompositeShape ball = CompositeShape::sphere(R);
  const double m = ball.mass(rho);
  const double dt = contact_duration(kn, e, m) / steps_per_contact;
  BodyInit init;
  init.position = {5.0 * R, 5.0 * R, R + 0.37 * vn * dt};
  init.velocity = {psi * vn, 0.0, -vn};
  add_body(w, ball, rho, init);
  LinearSpringDashpotParams p;
  p.normal_stiffness = kn;
  p.restitution = e;
  p.friction = mu;
  Simulation s(std::move(w), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{dt, 0.2 * R, {}});
  bool touched = false;
  for (int k = 0; k < 100 * steps_per_contact; ++k) {
    s.step();
    const bool in_contact = s.contact_stats().contacts > 0;
    touched = touched || in_contact;
    if (touched && !in_contact) break;
  }
  EXPECT_TRUE(touched);
  const auto& b = s.world().bodies;
  Rebound r;
  r.dvt = psi * vn - b.velocity[0].x;
  r.domega = b.angular_velocity[0].y;
  r.normal_e = b.velocity[0].z / vn;
  r.slip_ratio = -(b.velocity[0].x - R * b.angular_velocity[0].y) / (psi * vn);
  return r;
}

// Slip ratio of a contact that sticks throughout: the slip u obeys m_t u'' + gamma_t u' + k_t u = 0 with
// m_t = (2/7) m (1/m_t = 1/m + R^2/I), from u(0) = u0, spring unstretched, over the repulsive-only normal contact
// omega_0 T = 2 acos(zeta_n) / sqrt(1 - zeta_n^2); after that F_n = 0 and so F_t = 0.
double sticking_slip_ratio(double kn) {
  const double m = CompositeShape::sphere(R).mass(rho);
  const double zn = damping_factor(e), w0 = std::sqrt(kn / m);
  const double contact_time = 2.0 * std::acos(zn) / (w0 * std::sqrt(1.0 - zn * zn));
  const double kt = 2.0 / 7.0 * kn, mt = 2.0 / 7.0 * m;
  const double gamma_t = 0.5 * 2.0 * zn * std::sqrt(m * kn);  // tangential_damping_ratio 0.5 of gamma_n
  const double wt = std::sqrt(kt / mt), zt = gamma_t / (2.0 * std::sqrt(kt * mt));
  const double wd = wt * std::sqrt(1.0 - zt * zt);
  const double u_over_u0 = std::exp(-zt * wt * contact_time) *
                           (std::cos(wd * contact_time) - zt / std::sqrt(1.0 - zt * zt) * std::sin(wd * contact_time));
  return -u_over_u0;
}

// Ratio above which the contact slides for the whole impact: the slip u = psi v_n falls by (7/2) dv_t.
constexpr double psi_slide = 3.5 * mu * (1.0 + e);

TEST(ObliqueImpact, SlidesThroughoutAtLargeAngleWithTheCoulombLoss) {
  for (const double psi : {1.5 * psi_slide, 3.0 * psi_slide, 6.0 * psi_slide}) {
    const Rebound r = impact(psi);
    const double coulomb = mu * (1.0 + r.normal_e) * vn;
    std::printf(
        "psi=%.2f (sliding): dv_t = %.6f vs mu(1+e)v_n = %.6f (%+.1e), e_n = %.4f, "
        "R domega / dv_t = %.5f, beta_t = %.4f vs %.4f\n",
        psi, r.dvt, coulomb, r.dvt / coulomb - 1.0, r.normal_e, R * r.domega / r.dvt, r.slip_ratio,
        -1.0 + psi_slide / psi);
    EXPECT_NEAR(r.normal_e, e, 0.01 * e);
    // Sliding throughout, the tangential impulse is mu times the normal impulse, step by step.
    EXPECT_NEAR(r.dvt / coulomb, 1.0, 1e-9);
    // I domega = R m dv_t (arm R - delta/2: 0.3 % shorter at most here).
    EXPECT_NEAR(R * r.domega / r.dvt, 2.5, 0.01);
    EXPECT_NEAR(r.slip_ratio, -1.0 + 3.5 * mu * (1.0 + r.normal_e) / psi, 0.01);
  }
}

TEST(ObliqueImpact, SticksAtSmallAngleAndTheSlipReversesAsTheTangentialSpringSays) {
  // The rolling limit v_t' = (5/7) v_t (beta_t = 0) belongs to a rigid no-slip contact. The tangential spring
  // with k_t = (2/7) k_n rings at the normal frequency, so a sticking contact hands the slip back reversed:
  // beta_t tends to the closed form of the damped tangential oscillator (0.68 here) as psi -> 0, below the
  // ratio at which mu F_n near the end of the contact can no longer hold the spring (linear regime: beta_t
  // independent of psi).
  const double beta_stick = sticking_slip_ratio(kn_stiff);
  double beta_previous = 0.0, change_previous = 0.0;
  for (const double scale : {0.4, 0.2, 0.1, 0.05, 0.025}) {
    const double psi = scale * psi_slide;
    const Rebound r = impact(psi, kn_stiff, 200.0);
    std::printf(
        "psi=%.3f (sticking): beta_t = %.4f vs sticking closed form %.4f (%+.1e); v_t'/v_t = %.4f "
        "(rolling limit 5/7 = %.4f); R domega / dv_t = %.5f\n",
        psi, r.slip_ratio, beta_stick, r.slip_ratio / beta_stick - 1.0, 1.0 - r.dvt / (psi * vn), 5.0 / 7.0,
        R * r.domega / r.dvt);
    EXPECT_NEAR(R * r.domega / r.dvt, 2.5, 2.5e-3);  // angular momentum about the contact point is conserved
    if (scale <= 0.1) {
      // Measured 0.2 % above: first order in dt (t_c/200 here; 0.5 % at t_c/50), not in psi.
      EXPECT_NEAR(r.slip_ratio / beta_stick, 1.0, 5e-3);
      // The end-of-contact slip shrinks with psi: successive halvings of psi change beta_t less and less.
      const double change = std::abs(r.slip_ratio - beta_previous);
      if (change_previous > 0.0) {
        EXPECT_LT(change, change_previous);
      }
      if (beta_previous > 0.0) change_previous = change;
      beta_previous = r.slip_ratio;
    }
  }
}

}  // namespace
}  // namespace sheetflow
