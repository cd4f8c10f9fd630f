// Time step from the shortest contact duration (SPEC §3).
#include "sheetflow/dynamics/time_step.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace sheetflow {

namespace {

// Restitution of the repulsive-only law F_n = max(0, k_n delta + gamma_n v_n) at damping ratio zeta: the
// bodies part when the force (not the overlap) reaches zero, at omega_0 t = 2 acos(zeta) / sqrt(1 - zeta^2)
// (acosh and zeta^2 - 1 when overdamped), and e = exp(-zeta omega_0 t) (Schwager & Poeschel 2007,
// Granular Matter 9, 465). The textbook e = exp(-zeta pi / sqrt(1 - zeta^2)) belongs to the unclamped
// oscillator, which pulls the bodies together at the end of the contact.
double repulsive_restitution(double zeta) {
  if (zeta == 1.0) return std::exp(-2.0);
  if (zeta < 1.0) return std::exp(-2.0 * zeta * std::acos(zeta) / std::sqrt(1.0 - zeta * zeta));
  return std::exp(-2.0 * zeta * std::acosh(zeta) / std::sqrt(zeta * zeta - 1.0));
}

}  // namespace

double damping_factor(double e) {
  if (!(e > 0.0 && e <= 1.0)) throw std::invalid_argument("restitution must be in (0, 1]");
  if (e == 1.0) return 0.0;
  // repulsive_restitution falls monotonically from 1 at zeta = 0 to 0 as zeta grows: bisect.
  double lo = 0.0, hi = 1.0;
  while (repulsive_restitution(hi) > e) hi *= 2.0;
  for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (repulsive_restitution(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double contact_duration(double kn, double e, double m) {
  const double beta = damping_factor(e);
  if (!(beta < 1.0)) {
    std::ostringstream msg;
    msg << "restitution " << e << " makes the normal contact overdamped (damping ratio " << beta
        << " >= 1), so t_c = pi / omega_d is undefined: use a restitution above exp(-2) = 0.135";
    throw std::invalid_argument(msg.str());
  }
  const double gamma_n = 2.0 * beta * std::sqrt(m * kn);
  const double g = gamma_n / (2.0 * m);
  return std::numbers::pi / std::sqrt(kn / m - g * g);
}

double lightest_pair_reduced_mass(const Bodies& b) {
  double m1 = std::numeric_limits<double>::infinity(), m2 = m1;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.frozen(i)) continue;
    const double m = b.mass[i];
    if (m < m1) {
      m2 = m1;
      m1 = m;
    } else if (m < m2) {
      m2 = m;
    }
  }
  if (!std::isfinite(m1)) throw std::invalid_argument("the case has no mobile body: nothing to simulate");
  if (!std::isfinite(m2)) return m1;
  return m1 * m2 / (m1 + m2);
}

TimeStepChoice choose_time_step(double tc, double steps_per_contact, std::optional<double> user_dt,
                                const std::string& dt_key) {
  TimeStepChoice c;
  c.contact_duration = tc;
  if (user_dt) {
    if (!(*user_dt > 0.0)) throw std::invalid_argument(dt_key + " must be positive");
    if (*user_dt > tc / 10.0) {
      std::ostringstream m;
      m << dt_key << " = " << *user_dt << " s exceeds t_c/10 = " << tc / 10.0 << " s (contact duration t_c = " << tc
        << " s of the lightest body pair): the contacts would be unstable or badly resolved. "
        << "Lower " << dt_key << " to at most " << tc / 10.0 << " s, or remove it to use t_c/"
        << steps_per_contact << ", or lower the normal stiffness.";
      throw std::invalid_argument(m.str());
    }
    c.dt = *user_dt;
  } else {
    if (!(steps_per_contact >= 20.0))
      throw std::invalid_argument("time.steps_per_contact must be at least 20");
    c.dt = tc / steps_per_contact;
  }
  return c;
}

}  // namespace sheetflow
