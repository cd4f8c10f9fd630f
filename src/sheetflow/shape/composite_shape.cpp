// Exact mass properties and shape factors of the two-ball composite grain (SPEC §1, paper §2a eqs 2.2-2.7).
#include "sheetflow/shape/composite_shape.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace sheetflow {

namespace {

constexpr double pi = std::numbers::pi;

// A gamma2 printed with a rounded pi (e.g. "3.14159265359") may lie a hair above pi; closer than this it
// is taken as pi, farther it is refused.
constexpr double gamma2_rounding_tolerance_rad = 1e-9;

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

void require_positive_finite(double value, const char* name, const char* what) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string("composite shape: ") + name + " = " + format_number(value) +
                                " is not a positive finite number; give " + what);
  }
}

// The two partial spheres enter every formula through cos(gamma1) (ball 1, below the disc) and
// 1 - cos(gamma2) (ball 2, above it). The latter is written 2 sin^2(gamma2/2), which keeps the small
// cap of a nearly spherical grain (gamma2 -> 0) free of cancellation.
struct CapCosines {
  double c1;            // cos(gamma1), in [0, 1]
  double one_plus_c1;   // 1 + cos(gamma1)
  double c2;            // cos(gamma2), in [-1, 1]
  double one_minus_c2;  // 1 - cos(gamma2)
};

CapCosines cap_cosines(double gamma1, double gamma2) {
  const double half_sin = std::sin(0.5 * gamma2);
  return {std::cos(gamma1), 1.0 + std::cos(gamma1), std::cos(gamma2), 2.0 * half_sin * half_sin};
}

}  // namespace

CompositeShape::CompositeShape(double r1_m, double r2_m, double gamma2_rad) {
  require_positive_finite(r1_m, "r1", "the radius of ball 1, the larger ball, in metres");
  require_positive_finite(r2_m, "r2", "the radius of ball 2, the smaller ball, in metres");
  if (r2_m > r1_m) {
    throw std::invalid_argument("composite shape: r2 = " + format_number(r2_m) +
                                " m exceeds r1 = " + format_number(r1_m) +
                                " m; ball 1 is the larger ball (r2 <= r1): make r2 at most r1, e.g. swap the radii");
  }
  if (!std::isfinite(gamma2_rad) || gamma2_rad < 0.0 || gamma2_rad > pi + gamma2_rounding_tolerance_rad) {
    throw std::invalid_argument("composite shape: gamma2 = " + format_number(gamma2_rad) +
                                " rad is outside [0, pi]; choose gamma2 between 0 (a sphere) and pi "
                                "(two touching balls), e.g. 0.625pi");
  }
  r1_ = r1_m;
  r2_ = r2_m;
  gamma2_ = std::min(gamma2_rad, pi);
  // Closure of the joining disc, R1 sin(gamma1) = R2 sin(gamma2), with gamma1 in [0, pi/2] (SPEC §1).
  gamma1_ = std::asin(std::min(1.0, (r2_ / r1_) * std::sin(gamma2_)));
}

CompositeShape CompositeShape::sphere(double radius_m) {
  // Ball 2 coincides with ball 1; is_sphere() tells callers that one ball represents the body.
  return CompositeShape(radius_m, radius_m, 0.0);
}

CompositeShape CompositeShape::with_equivalent_diameter(double d_n_m, double r2_over_r1, double gamma2_rad) {
  require_positive_finite(d_n_m, "d_n", "the volume-equivalent diameter in metres");
  if (!(std::isfinite(r2_over_r1) && r2_over_r1 > 0.0 && r2_over_r1 <= 1.0)) {
    throw std::invalid_argument("composite shape: r2/r1 = " + format_number(r2_over_r1) +
                                " is outside (0, 1]; give the ratio of the smaller ball's radius to the larger's");
  }
  // Scale the unit-r1 shape until V = pi d_n^3 / 6 (SPEC §1, sizing at fixed mass).
  const CompositeShape unit(1.0, r2_over_r1, gamma2_rad);
  const double r1 = std::cbrt(pi * d_n_m * d_n_m * d_n_m / (6.0 * unit.volume()));
  return CompositeShape(r1, r2_over_r1 * r1, gamma2_rad);
}

double CompositeShape::ball1_centre_z() const {
  return -r1_ * std::cos(gamma1_);
}
double CompositeShape::ball2_centre_z() const {
  return -r2_ * std::cos(gamma2_);
}

double CompositeShape::volume() const {
  // Paper eq. 2.2, V = (pi/3)[R1^3 (2 + 3c1 - c1^3) + R2^3 (2 - 3c2 + c2^3)], with the factorisations
  // 2 + 3c - c^3 = (1 + c)^2 (2 - c) and 2 - 3c + c^3 = (1 - c)^2 (2 + c).
  const CapCosines k = cap_cosines(gamma1_, gamma2_);
  return pi / 3.0 *
         (r1_ * r1_ * r1_ * k.one_plus_c1 * k.one_plus_c1 * (2.0 - k.c1) +
          r2_ * r2_ * r2_ * k.one_minus_c2 * k.one_minus_c2 * (2.0 + k.c2));
}

double CompositeShape::z_cm() const {
  // Eqs 2.3-2.4 with the sign of eq. 2.3a corrected (SPEC §1 erratum): partial sphere 1 lies below the
  // disc, so its first moment is negative. M_k z_k / rho = -/+ pi R_k^4 (1/4 +/- 2c/3 + c^2/2 - c^4/12),
  // and 3 + 8c + 6c^2 - c^4 = (1 + c)^3 (3 - c), 3 - 8c + 6c^2 - c^4 = (1 - c)^3 (3 + c).
  const CapCosines k = cap_cosines(gamma1_, gamma2_);
  const double first_moment_1 = -pi / 12.0 * std::pow(r1_, 4) * std::pow(k.one_plus_c1, 3) * (3.0 - k.c1);
  const double first_moment_2 = pi / 12.0 * std::pow(r2_, 4) * std::pow(k.one_minus_c2, 3) * (3.0 + k.c2);
  return (first_moment_1 + first_moment_2) / volume();
}

Vec3 CompositeShape::inertia_cm_per_density() const {
  // Moments about the disc centre, paper eq. 2.6a,b (checked: exact as printed), in the factorised forms
  //   (1 + c)(16 + 29c + 11c^2 - c^3 + c^4) = (1 + c)^3 (16 - 3c + c^2),
  //   (1 + c)(8 + 7c - 7c^2 - 3c^3 + 3c^4)   = (1 + c)^3 (8 - 9c + 3c^2),
  // and the same with c -> -c for partial sphere 2 (its mirror image).
  const CapCosines k = cap_cosines(gamma1_, gamma2_);
  const double cap1 = std::pow(r1_, 5) * std::pow(k.one_plus_c1, 3);
  const double cap2 = std::pow(r2_, 5) * std::pow(k.one_minus_c2, 3);
  const double transverse_disc =
      pi / 60.0 * (cap1 * (16.0 - 3.0 * k.c1 + k.c1 * k.c1) + cap2 * (16.0 + 3.0 * k.c2 + k.c2 * k.c2));
  const double axial =
      pi / 30.0 * (cap1 * (8.0 - 9.0 * k.c1 + 3.0 * k.c1 * k.c1) + cap2 * (8.0 + 9.0 * k.c2 + 3.0 * k.c2 * k.c2));
  // Parallel-axis theorem to the centre of mass, eq. 2.7: I'1 = I'2 = I1 - M z_CM^2, I'3 = I3.
  const double z = z_cm();
  const double transverse_cm = transverse_disc - volume() * z * z;
  return {transverse_cm, transverse_cm, axial};
}

double CompositeShape::length() const {
  return r1_ * (1.0 + std::cos(gamma1_)) + r2_ * cap_cosines(gamma1_, gamma2_).one_minus_c2;
}

double CompositeShape::equivalent_diameter() const {
  return std::cbrt(6.0 * volume() / pi);
}

double CompositeShape::surface_area() const {
  // Exposed caps of the two balls: 2 pi R1^2 (1 + cos g1) + 2 pi R2^2 (1 - cos g2) (SPEC §1).
  const CapCosines k = cap_cosines(gamma1_, gamma2_);
  return 2.0 * pi * (r1_ * r1_ * k.one_plus_c1 + r2_ * r2_ * k.one_minus_c2);
}

ShapeFactors CompositeShape::shape_factors() const {
  // Orthogonal axes a >= b >= c: a = length along the symmetry axis, b = c = 2 R1 (the equator of ball 1,
  // whose centre is never above the disc). a - 2 R1 = D - (R1 - R2) >= 0 because ball 2 is not strictly
  // inside ball 1, so a is the longest axis.
  const double a = length();
  const double b = width();
  const double c = width();
  const double d_n = equivalent_diameter();
  ShapeFactors factors;
  factors.corey = c / std::sqrt(a * b);
  factors.mps = std::cbrt(c * c / (a * b));
  factors.wadell_operational = d_n / a;
  factors.wadell_true = std::cbrt(pi) * std::pow(6.0 * volume(), 2.0 / 3.0) / surface_area();
  factors.krumbein = std::cbrt(b * c / (a * a));
  return factors;
}

CompositeShape CompositeShape::scaled(double factor) const {
  require_positive_finite(factor, "scale factor", "a positive finite scale factor");
  return CompositeShape(factor * r1_, factor * r2_, gamma2_);
}

std::string CompositeShape::describe() const {
  std::ostringstream out;
  out.precision(6);
  if (is_sphere()) {
    out << "sphere r=" << r1_;
  } else {
    out << "composite r1=" << r1_ << " r2=" << r2_ << " gamma2=" << gamma2_ / pi << "pi";
  }
  return out.str();
}

namespace {

// Parses the whole of `text` as a finite real number (one leading '+' allowed); false on failure.
bool parse_real(std::string_view text, double& value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  return text;
}

}  // namespace

double parse_angle(const std::string& text) {
  const auto refuse = [&text]() -> std::invalid_argument {
    return std::invalid_argument("angle '" + text +
                                 "' is neither radians nor a multiple of pi; write e.g. 1.9635, 0.625pi, "
                                 "0.625*pi, 5pi/8 or pi");
  };
  std::string lowered;
  for (const char ch : trim(text)) lowered += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const std::string_view body = lowered;

  const std::size_t pi_at = body.find("pi");
  if (pi_at == std::string_view::npos) {
    double radians = 0.0;
    if (!parse_real(body, radians)) throw refuse();
    return radians;
  }
  // [coefficient][*]pi[/denominator]
  std::string_view coefficient_text = trim(body.substr(0, pi_at));
  if (!coefficient_text.empty() && coefficient_text.back() == '*') {
    coefficient_text.remove_suffix(1);
    coefficient_text = trim(coefficient_text);
    if (coefficient_text.empty()) throw refuse();
  }
  double coefficient = 1.0;
  if (coefficient_text == "-") {
    coefficient = -1.0;
  } else if (!coefficient_text.empty() && coefficient_text != "+" && !parse_real(coefficient_text, coefficient)) {
    throw refuse();
  }
  const std::string_view rest = trim(body.substr(pi_at + 2));
  double denominator = 1.0;
  if (!rest.empty()) {
    if (rest.front() != '/' || !parse_real(trim(rest.substr(1)), denominator) || denominator == 0.0) {
      throw refuse();
    }
  }
  return coefficient * pi / denominator;
}

}  // namespace sheetflow
