// The damped Hertz collision in scale-free form: restitution and duration against the damping coefficient.
#include "sheetflow/contact/laws/hertz_mindlin.hpp"

#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace sheetflow {

namespace {

struct Collision {
  double restitution = 1.0;
  double duration = 0.0;  // in units of (m*^2 / (K^2 v))^(1/5), K = (4/3) E* sqrt(R*)
};

// Units m* = 1, K = 1, impact speed 1: the overlap x obeys x'' = -max(0, x^1.5 + eta sqrt(1.5) x^0.25 x')
// (S_n = 2 E* sqrt(R* x) = 1.5 K sqrt(x)). Any other mass, modulus, radius or speed is this collision scaled,
// so e depends on eta alone. RK4 from first touch to separation: the force back at zero while the balls part
// (or the overlap at zero), located by linear interpolation within the last step.
Collision scaled_collision(double eta) {
  const double c = eta * std::sqrt(1.5);
  const auto unclamped = [c](double x, double v) {
    const double xp = std::max(x, 0.0);
    return xp * std::sqrt(xp) + c * std::sqrt(std::sqrt(xp)) * v;
  };
  const auto force = [&](double x, double v) { return std::max(0.0, unclamped(x, v)); };
  const double h = 5.0e-5;
  double x = 0.0, v = 1.0, t = 0.0;
  for (int step = 0; step < 10'000'000; ++step) {
    const double k1x = v, k1v = -force(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = -force(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = -force(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = -force(x + h * k3x, v + h * k3v);
    const double x1 = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double v1 = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (v1 < 0.0) {
      // Parting: the contact ends where the repulsive force (or the overlap) first reaches zero.
      const double g0 = std::min(unclamped(x, v), x), g1 = std::min(unclamped(x1, v1), x1);
      if (g1 <= 0.0) {
        const double s = g0 > 0.0 ? g0 / (g0 - g1) : 0.0;
        return {-(v + s * (v1 - v)), t + s * h};
      }
    }
    x = x1, v = v1, t += h;
  }
  throw std::logic_error("hertz collision did not end");
}

}  // namespace

double hertz_damping_coefficient(double e) {
  // Each law and each time step asks again: remembered per restitution.
  static std::mutex guard;
  static std::map<double, double> known;
  {
    const std::lock_guard<std::mutex> lock(guard);
    if (const auto it = known.find(e); it != known.end()) return it->second;
  }
  if (!(e > 0.1 && e <= 1.0)) {
    std::ostringstream m;
    m << "restitution " << e << " is outside (0.1, 1], the range of the damped Hertz contact";
    throw std::invalid_argument(m.str());
  }
  double eta = 0.0;
  if (e < 1.0) {
    // e falls monotonically as eta grows: bisect.
    double lo = 0.0, hi = 0.5;
    while (scaled_collision(hi).restitution > e) hi *= 2.0;
    for (int k = 0; k < 60 && hi - lo > 1e-10 * hi; ++k) {
      const double mid = 0.5 * (lo + hi);
      (scaled_collision(mid).restitution > e ? lo : hi) = mid;
    }
    eta = 0.5 * (lo + hi);
  }
  const std::lock_guard<std::mutex> lock(guard);
  known.emplace(e, eta);
  return eta;
}

double hertz_contact_duration(double eta, double e_star, double r_star, double m_star, double v) {
  const double k = 4.0 / 3.0 * e_star * std::sqrt(r_star);
  return scaled_collision(eta).duration * std::pow(m_star * m_star / (k * k * v), 0.2);
}

}  // namespace sheetflow
