// Hertz normal force with a Mindlin tangential spring capped by Coulomb friction, damped in proportion to the
// contact stiffness (Tsuji, Tanaka & Ishida 1992; the form of LIGGGHTS' hertz model). SPEC §3 names it as an
// alternative to the linear spring-dashpot behind the same interface; docs/MODEL.md, "Hertz-Mindlin".
#pragma once

#include <algorithm>
#include <cmath>

#include "sheetflow/contact/laws/coulomb_spring.hpp"
#include "sheetflow/math/vec3.hpp"

namespace sheetflow {

struct HertzMindlinParams {
  double youngs_modulus = 5.0e7;  // E, Pa, of every ball, fixed balls and walls included
  double poisson_ratio = 0.3;     // nu
  double restitution = 0.8;       // e, normal coefficient of restitution (the same at every impact speed)
  double friction = 0.5;          // mu, Coulomb coefficient
  double impact_speed = 1.0;      // m/s: the contact duration at this normal speed sets the time step
};

// The normal damping coefficient eta (F_n = (4/3) E* sqrt(R*) delta^1.5 + eta sqrt(S_n m*) v_n, repulsive
// only, S_n = 2 E* sqrt(R* delta)) with which a contact rebounds with restitution e in (0, 1]: found by
// integrating the scale-free collision (its e depends on eta alone). Not LIGGGHTS' -2 sqrt(5/6) ln e /
// sqrt(ln^2 e + pi^2), which rebounds a few per cent off e once the force is kept repulsive (docs/MODEL.md).
double hertz_damping_coefficient(double restitution);

// Duration of a Hertz contact (s) at normal impact speed v (m/s), with damping coefficient eta, for effective
// modulus E* (Pa), effective radius R* (m) and reduced mass m* (kg): from first touch to separation.
double hertz_contact_duration(double eta, double effective_modulus_Pa, double effective_radius_m,
                              double reduced_mass_kg, double impact_speed_m_per_s);

// Evaluator with the interface of LinearSpringDashpot: the same contact loop serves both (contact_forces.hpp).
class HertzMindlin {
 public:
  explicit HertzMindlin(const HertzMindlinParams& p)
      // Two balls of the same material: 1/E* = 2 (1 - nu^2) / E, 1/G* = 4 (2 - nu)(1 + nu) / E.
      : e_star_(p.youngs_modulus / (2.0 * (1.0 - p.poisson_ratio * p.poisson_ratio))),
        g_star_(p.youngs_modulus / (4.0 * (2.0 - p.poisson_ratio) * (1.0 + p.poisson_ratio))),
        eta_(hertz_damping_coefficient(p.restitution)),
        mu_(p.friction) {}

  // overlap > 0 (m); n: unit normal from a to b; vc: velocity of a's contact point minus b's (m/s); m_eff:
  // reduced mass of the two bodies (kg); spring: tangential displacement, updated in place (m); r_eff: R* =
  // R_a R_b / (R_a + R_b), or R_a against a wall (m). Returns the force on a (N). Branch-free, as
  // LinearSpringDashpot::force, so that a batch of contacts vectorizes.
  Vec3 force(double overlap, const Vec3& n, const Vec3& vc, double m_eff, Vec3& spring, double dt, double r_eff) const {
    const double vn = dot(vc, n);  // > 0 while approaching
    const double a = std::sqrt(r_eff * overlap);  // contact radius (m)
    const double sn = 2.0 * e_star_ * a;          // dF_n / d(overlap), N/m
    const double kt = 8.0 * g_star_ * a;          // Mindlin's tangential stiffness, N/m
    const double fn = std::max(0.0, (2.0 / 3.0) * sn * overlap + eta_ * std::sqrt(sn * m_eff) * vn);
    const Vec3 vt = vc - vn * n;

    const double gamma_t = eta_ * std::sqrt(kt * m_eff);
    const Vec3 ft = coulomb_capped_spring(spring, n, vt, kt, gamma_t, mu_ * fn, dt);
    return ft - fn * n;
  }

  // Rolling resistance is not offered with this law (the case reader refuses it); the contact loop's
  // rolling path is compiled for every law.
  Vec3 rolling_moment(Vec3&, const Vec3&, const Vec3&, double, double, double) const { return Vec3{}; }

  double effective_modulus() const { return e_star_; }
  double effective_shear_modulus() const { return g_star_; }
  double damping_coefficient() const { return eta_; }
  double friction() const { return mu_; }
  double rolling_friction() const { return 0.0; }

 private:
  double e_star_, g_star_, eta_, mu_;
};

}  // namespace sheetflow
