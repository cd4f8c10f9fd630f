// Linear spring-dashpot normal force with a Coulomb-capped tangential spring (Cundall & Strack 1979; SPEC §3).
#pragma once

#include <algorithm>
#include <cmath>

#include "sheetflow/dynamics/time_step.hpp"
#include "sheetflow/contact/laws/coulomb_spring.hpp"
#include "sheetflow/math/vec3.hpp"

namespace sheetflow {

// k_t / k_n when the tangential stiffness is not set (SPEC §3).
inline constexpr double kDefaultTangentialToNormalStiffness = 2.0 / 7.0;

struct LinearSpringDashpotParams {
  double normal_stiffness = 9.0e3;        // k_n, N/m
  double tangential_stiffness = 0.0;      // k_t, N/m; <= 0 means (2/7) k_n
  double restitution = 0.8;               // e, normal coefficient of restitution
  double friction = 0.5;                  // mu, Coulomb coefficient
  double tangential_damping_ratio = 0.5;  // gamma_t / gamma_n
  // mu_r: rolling resistance, the largest rolling moment over R* F_n (dimensionless; 0 = none, the default).
  // A sensitivity only (docs/MODEL.md): the paper's grains resist rolling by their shape alone.
  double rolling_friction = 0.0;
};

// Evaluator: from overlap, normal, contact-point velocity and spring history to the force on body a.
// The same evaluator serves ball pairs, walls and fixed balls (infinite mass on the fixed side).
class LinearSpringDashpot {
 public:
  explicit LinearSpringDashpot(const LinearSpringDashpotParams& p)
      : kn_(p.normal_stiffness),
        kt_(p.tangential_stiffness > 0.0 ? p.tangential_stiffness
                                           : kDefaultTangentialToNormalStiffness * p.normal_stiffness),
        two_beta_sqrt_kn_(2.0 * damping_factor(p.restitution) * std::sqrt(p.normal_stiffness)),
        mu_(p.friction),
        gt_ratio_(p.tangential_damping_ratio),
        mu_r_(p.rolling_friction) {}

  // overlap > 0 (m); n: unit normal from a to b; vc: velocity of a's contact point minus b's (m/s);
  // m_eff: reduced mass of the two bodies (kg); spring: tangential displacement, updated in place (m).
  // Returns the force on a (N); b receives its negative. Written without branches (both sides of each
  // choice computed, one selected) so that a loop of it over a batch of contacts vectorizes (pair_batch.hpp);
  // the selected values are those of the plain if/else form.
  // r_eff (the effective radius, which the Hertz law needs) is not used.
  Vec3 force(double overlap, const Vec3& n, const Vec3& vc, double m_eff, Vec3& spring, double dt,
             double /*r_eff*/ = 0.0) const {
    const double vn = dot(vc, n);  // > 0 while approaching
    const double gamma_n = two_beta_sqrt_kn_ * std::sqrt(m_eff);
    const double fn = std::max(0.0, kn_ * overlap + gamma_n * vn);
    const Vec3 vt = vc - vn * n;

    const double gamma_t = gt_ratio_ * gamma_n;
    const Vec3 ft = coulomb_capped_spring(spring, n, vt, kt_, gamma_t, mu_ * fn, dt);
    return ft - fn * n;
  }

  // Rolling resistance, elastic-plastic spring (Iwashita & Oda 1998; Ai et al. 2011, "type C" without its
  // dashpot): the moment on a follows -k_r * (relative rolling angle) with k_r = k_t R*^2 and is capped at
  // mu_r R* F_n. moment: history, updated in place (N m); n: unit normal from a to b; w_rel: angular velocity
  // of a minus b (rad/s); r_eff: R* = R_a R_b / (R_a + R_b), or R_a against a wall (m); fn >= 0 (N).
  // Returns the moment on a (b receives its negative). Twisting (w_rel along n) is not resisted.
  Vec3 rolling_moment(Vec3& moment, const Vec3& n, const Vec3& w_rel, double r_eff, double fn, double dt) const {
    const double m_old2 = norm2(moment);
    moment -= dot(moment, n) * n;
    const double m_new2 = norm2(moment);
    if (m_new2 > 0.0) moment *= std::sqrt(m_old2 / m_new2);
    const Vec3 w_roll = w_rel - dot(w_rel, n) * n;
    moment -= (kt_ * r_eff * r_eff * dt) * w_roll;
    const double cap = mu_r_ * r_eff * fn, m2 = norm2(moment);
    if (m2 > cap * cap) moment *= cap / std::sqrt(m2);
    return moment;
  }

  double normal_stiffness() const { return kn_; }
  double tangential_stiffness() const { return kt_; }
  double friction() const { return mu_; }
  double rolling_friction() const { return mu_r_; }

 private:
  double kn_, kt_, two_beta_sqrt_kn_, mu_, gt_ratio_, mu_r_;
};

}  // namespace sheetflow
