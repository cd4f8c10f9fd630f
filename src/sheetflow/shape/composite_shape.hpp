// Geometry and exact mass properties of a grain made of two overlapping balls (SPEC §1, paper §2a).
#pragma once

#include <string>

#include "sheetflow/math/vec3.hpp"

namespace sheetflow {

// Shape factors of the body's orthogonal axes a >= b >= c (SPEC §1).
struct ShapeFactors {
  double corey = 1.0;               // c / sqrt(a b)
  double mps = 1.0;                 // maximum projection sphericity (c^2 / (a b))^(1/3)
  double wadell_operational = 1.0;  // d_n / a
  double wadell_true = 1.0;         // pi^(1/3) (6 V)^(2/3) / S
  double krumbein = 1.0;            // intercept sphericity (b c / a^2)^(1/3)
};

// Union of ball 1 (radius r1, below the joining disc) and ball 2 (radius r2 <= r1, above it).
// Body frame of the disc: symmetry axis z, joining disc in the plane z = 0. Lengths in metres.
class CompositeShape {
 public:
  // Refuses (std::invalid_argument, naming the parameter) r1 <= 0, r2 <= 0, r2 > r1, gamma2 outside [0, pi].
  CompositeShape(double r1_m, double r2_m, double gamma2_rad);

  static CompositeShape sphere(double radius_m);
  // Shape with radius ratio r2/r1 and angle gamma2, scaled so that its volume is that of a sphere of
  // diameter d_n (SPEC §1, "sizing at fixed mass").
  static CompositeShape with_equivalent_diameter(double d_n_m, double r2_over_r1, double gamma2_rad);

  double r1() const { return r1_; }
  double r2() const { return r2_; }
  double gamma1() const { return gamma1_; }
  double gamma2() const { return gamma2_; }
  // True when ball 2 lies inside ball 1 (gamma2 = 0): the body is the sphere of radius r1.
  bool is_sphere() const { return gamma2_ == 0.0; }

  // Ball centres on the axis in the disc frame: z_c1 = -r1 cos(gamma1), z_c2 = -r2 cos(gamma2).
  double ball1_centre_z() const;
  double ball2_centre_z() const;

  double volume() const;      // paper eq. 2.2, m^3
  double z_cm() const;        // centre of mass in the disc frame (eq. 2.3 with corrected sign), m
  // Principal moments about the centre of mass per unit density (eq. 2.6-2.7), m^5; multiply by density.
  // Components: (I'1, I'2, I'3), I'3 about the symmetry axis.
  Vec3 inertia_cm_per_density() const;
  Vec3 inertia_cm(double density_kg_per_m3) const { return inertia_cm_per_density() * density_kg_per_m3; }
  double mass(double density_kg_per_m3) const { return volume() * density_kg_per_m3; }

  double length() const;               // a = r1 (1 + cos g1) + r2 (1 - cos g2), along the axis, m
  double width() const { return 2.0 * r1_; }  // b = c = 2 r1, m
  double equivalent_diameter() const;  // d_n = (6 V / pi)^(1/3), m
  double surface_area() const;         // S = 2 pi r1^2 (1 + cos g1) + 2 pi r2^2 (1 - cos g2), m^2
  ShapeFactors shape_factors() const;

  CompositeShape scaled(double factor) const;
  std::string describe() const;  // e.g. "composite r1=... r2=... gamma2=0.625pi"

 private:
  double r1_, r2_, gamma1_, gamma2_;
};

// Parses an angle given in radians ("1.9635") or as a multiple of pi ("0.625pi", "5pi/8", "pi").
// Throws std::invalid_argument with the offending text.
double parse_angle(const std::string& text);

}  // namespace sheetflow
