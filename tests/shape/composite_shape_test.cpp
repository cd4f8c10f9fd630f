// Checks the composite grain's closed-form geometry and mass properties (SPEC §1, paper eqs 2.2-2.7) against
// an independent Gauss-Legendre quadrature over the union of the two balls, plus limits, sizing and parsing.
#include "sheetflow/shape/composite_shape.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------------------
// Independent reference: the body is the union of two balls centred on the z axis. Every slice z = const of
// the union is the larger of the two concentric discs, so volume, moments and inertia are 1-D integrals of
// closed-form disc quantities. Nothing below uses the production formulas.

struct Ball {
  double centre_z;
  double radius;
};

// The two balls from the definition of the shape only: the joining circle of radius s = R2 sin(gamma2) lies
// in the plane z = 0, ball 2's centre is at -R2 cos(gamma2), and ball 1, which passes through the same
// circle, has its centre below the plane at -sqrt(R1^2 - s^2).
std::array<Ball, 2> balls_of(double r1, double r2, double gamma2) {
  const double s = r2 * std::sin(gamma2);
  return {Ball{-std::sqrt(std::max(0.0, r1 * r1 - s * s)), r1}, Ball{-r2 * std::cos(gamma2), r2}};
}

struct GaussRule {
  std::vector<double> node, weight;  // on [-1, 1]
};

// n-point Gauss-Legendre rule by Newton iteration on the Legendre polynomial P_n.
GaussRule gauss_legendre(int n) {
  GaussRule rule;
  const double nd = static_cast<double>(n);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(pi * (static_cast<double>(i) + 0.75) / (nd + 0.5));
    double derivative = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p_previous = 1.0;
      double p = x;
      for (int k = 2; k <= n; ++k) {
        const double kd = static_cast<double>(k);
        const double p_next = ((2.0 * kd - 1.0) * x * p - (kd - 1.0) * p_previous) / kd;
        p_previous = p;
        p = p_next;
      }
      derivative = nd * (x * p - p_previous) / (x * x - 1.0);
      const double step = p / derivative;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    rule.node.push_back(x);
    rule.weight.push_back(2.0 / ((1.0 - x * x) * derivative * derivative));
  }
  return rule;
}

// Squared radius of the union's slice at height z: the larger of the two discs (zero outside both balls).
double union_slice_radius_squared(const std::array<Ball, 2>& balls, double z) {
  double r_squared = 0.0;
  for (const Ball& ball : balls) {
    const double offset = z - ball.centre_z;
    r_squared = std::max(r_squared, ball.radius * ball.radius - offset * offset);
  }
  return r_squared;
}

// Integral over z of f(z, r^2(z)), the axis split at every point where the integrand stops being one
// polynomial: the poles of each ball and the height where the two discs are equal; each piece is cut into
// panels with an 8-point Gauss-Legendre rule.
double integrate_over_slices(const std::array<Ball, 2>& balls,
                             const std::function<double(double z, double r_squared)>& f) {
  static const GaussRule rule = gauss_legendre(8);
  constexpr int panels_per_piece = 16;
  std::vector<double> breaks;
  for (const Ball& ball : balls) {
    breaks.push_back(ball.centre_z - ball.radius);
    breaks.push_back(ball.centre_z + ball.radius);
  }
  const double bottom = *std::min_element(breaks.begin(), breaks.end());
  const double top = *std::max_element(breaks.begin(), breaks.end());
  // r1^2 = r2^2 is linear in z: R1^2 - (z - z1)^2 = R2^2 - (z - z2)^2.
  const double z1 = balls[0].centre_z;
  const double z2 = balls[1].centre_z;
  const double r1 = balls[0].radius;
  const double r2 = balls[1].radius;
  if (z1 != z2) {
    const double equal_discs = (r1 * r1 - r2 * r2 - z1 * z1 + z2 * z2) / (2.0 * (z2 - z1));
    if (equal_discs > bottom && equal_discs < top) breaks.push_back(equal_discs);
  }
  std::sort(breaks.begin(), breaks.end());
  double sum = 0.0;
  for (std::size_t piece = 0; piece + 1 < breaks.size(); ++piece) {
    const double width = (breaks[piece + 1] - breaks[piece]) / panels_per_piece;
    for (int panel = 0; panel < panels_per_piece; ++panel) {
      const double centre = breaks[piece] + (static_cast<double>(panel) + 0.5) * width;
      for (std::size_t q = 0; q < rule.node.size(); ++q) {
        const double z = centre + 0.5 * width * rule.node[q];
        const double r_squared = union_slice_radius_squared(balls, z);
        if (r_squared > 0.0) sum += 0.5 * width * rule.weight[q] * f(z, r_squared);
      }
    }
  }
  return sum;
}

struct QuadratureProperties {
  double volume, z_cm, inertia_transverse_cm, inertia_axial, surface_area;
};

// Per unit density. Transverse moment of a thin disc about a diameter through the CM line: pi r^4 / 4 +
// pi r^2 (z - z_cm)^2; axial: pi r^4 / 2. Surface area as the derivative of the union volume when both balls
// grow by eps (the union's outer parallel body), by the second-order one-sided difference.
QuadratureProperties quadrature_properties(double r1, double r2, double gamma2) {
  const std::array<Ball, 2> balls = balls_of(r1, r2, gamma2);
  const auto volume_of = [](const std::array<Ball, 2>& b) {
    return integrate_over_slices(b, [](double, double rr) { return pi * rr; });
  };
  QuadratureProperties p{};
  p.volume = volume_of(balls);
  p.z_cm = integrate_over_slices(balls, [](double z, double rr) { return pi * rr * z; }) / p.volume;
  const double z_cm = p.z_cm;
  p.inertia_transverse_cm = integrate_over_slices(
      balls, [z_cm](double z, double rr) { return pi * rr * rr / 4.0 + pi * rr * (z - z_cm) * (z - z_cm); });
  p.inertia_axial = integrate_over_slices(balls, [](double, double rr) { return pi * rr * rr / 2.0; });
  const double eps = 1e-4 * r1;
  const auto grown = [&balls](double by) {
    return std::array<Ball, 2>{Ball{balls[0].centre_z, balls[0].radius + by},
                               Ball{balls[1].centre_z, balls[1].radius + by}};
  };
  p.surface_area = (-3.0 * p.volume + 4.0 * volume_of(grown(eps)) - volume_of(grown(2.0 * eps))) / (2.0 * eps);
  return p;
}

struct ShapeCase {
  const char* name;
  double r1, r2, gamma2;
};

const std::vector<ShapeCase>& quadrature_cases() {
  static const std::vector<ShapeCase> cases = {
      {"sphere (gamma2 = 0)", 1.0, 0.5, 0.0},
      {"nearly a sphere (gamma2 = 0.01)", 1.0, 0.5, 0.01},
      {"R2/R1 = 1/2, gamma2 = pi/2", 1.0, 0.5, pi / 2.0},
      {"beach sand R2/R1 = 1/2, gamma2 = 5pi/8", 1.0, 0.5, 5.0 * pi / 8.0},
      {"R2/R1 = 1/2, gamma2 = pi (touching balls)", 1.0, 0.5, pi},
      {"perfect dumbbell R2 = R1, gamma2 = pi", 1.0, 1.0, pi},
      {"R2/R1 = 0.8, gamma2 = 0.3pi", 1.0, 0.8, 0.3 * pi},
      {"R2/R1 = 0.8, gamma2 = 0.8pi", 1.0, 0.8, 0.8 * pi},
      {"equal balls, gamma2 = 0.75pi", 1.0, 1.0, 0.75 * pi},
      {"equal balls, gamma2 = pi/3 (coincident: one sphere)", 1.0, 1.0, pi / 3.0},
      {"small second ball R2/R1 = 0.2, gamma2 = 0.9pi", 1.0, 0.2, 0.9 * pi},
      {"grain size R1 = 2.5 mm, R2 = 1.25 mm, gamma2 = 3pi/8", 2.5e-3, 1.25e-3, 3.0 * pi / 8.0},
  };
  return cases;
}

// Relative difference; a quantity that vanishes (z_cm of the dumbbell) is measured against 1e-6 r1^power.
double relative_error(double value, double reference, double scale) {
  return std::abs(value - reference) / std::max(std::abs(reference), scale);
}

constexpr double quadrature_tolerance = 1e-9;

// Checks one property over all shapes and prints the worst relative disagreement.
void expect_agreement_with_quadrature(const char* property,
                                      const std::function<double(const CompositeShape&)>& closed_form,
                                      const std::function<double(const QuadratureProperties&)>& quadrature,
                                      int length_power, double tolerance = quadrature_tolerance) {
  double worst = 0.0;
  for (const ShapeCase& c : quadrature_cases()) {
    SCOPED_TRACE(c.name);
    const CompositeShape shape(c.r1, c.r2, c.gamma2);
    const double reference = quadrature(quadrature_properties(c.r1, c.r2, c.gamma2));
    const double error = relative_error(closed_form(shape), reference, 1e-6 * std::pow(c.r1, length_power));
    EXPECT_LE(error, tolerance) << property << ": closed form " << closed_form(shape) << ", quadrature " << reference;
    worst = std::max(worst, error);
  }
  std::cout << "[ measured ] " << property << ": max relative error vs quadrature " << worst << '\n';
}

TEST(CompositeShape, QuadratureRuleIntegratesAUnitBallExactly) {
  const std::array<Ball, 2> one_ball{Ball{0.3, 1.0}, Ball{0.3, 1.0}};
  const double volume = integrate_over_slices(one_ball, [](double, double rr) { return pi * rr; });
  EXPECT_NEAR(volume, 4.0 / 3.0 * pi, 1e-13);
}

TEST(CompositeShape, VolumeEqualsQuadratureOverTheUnionOfTwoBalls) {
  expect_agreement_with_quadrature(
      "volume", [](const CompositeShape& s) { return s.volume(); },
      [](const QuadratureProperties& q) { return q.volume; }, 3);
}

TEST(CompositeShape, CentreOfMassEqualsQuadratureOverTheUnionOfTwoBalls) {
  expect_agreement_with_quadrature(
      "z_cm", [](const CompositeShape& s) { return s.z_cm(); }, [](const QuadratureProperties& q) { return q.z_cm; },
      1);
}

TEST(CompositeShape, TransverseMomentsAboutTheCentreOfMassEqualQuadrature) {
  expect_agreement_with_quadrature(
      "I'1", [](const CompositeShape& s) { return s.inertia_cm_per_density().x; },
      [](const QuadratureProperties& q) { return q.inertia_transverse_cm; }, 5);
  expect_agreement_with_quadrature(
      "I'2", [](const CompositeShape& s) { return s.inertia_cm_per_density().y; },
      [](const QuadratureProperties& q) { return q.inertia_transverse_cm; }, 5);
}

TEST(CompositeShape, AxialMomentEqualsQuadrature) {
  expect_agreement_with_quadrature(
      "I'3", [](const CompositeShape& s) { return s.inertia_cm_per_density().z; },
      [](const QuadratureProperties& q) { return q.inertia_axial; }, 5);
}

TEST(CompositeShape, SurfaceAreaEqualsGrowthRateOfTheUnionVolume) {
  expect_agreement_with_quadrature(
      "surface area", [](const CompositeShape& s) { return s.surface_area(); },
      [](const QuadratureProperties& q) { return q.surface_area; }, 2, 1e-6);
}

TEST(CompositeShape, LengthIsTheExtentOfTheUnionAlongTheAxis) {
  for (const ShapeCase& c : quadrature_cases()) {
    SCOPED_TRACE(c.name);
    const std::array<Ball, 2> balls = balls_of(c.r1, c.r2, c.gamma2);
    const double bottom = std::min(balls[0].centre_z - balls[0].radius, balls[1].centre_z - balls[1].radius);
    const double top = std::max(balls[0].centre_z + balls[0].radius, balls[1].centre_z + balls[1].radius);
    const CompositeShape shape(c.r1, c.r2, c.gamma2);
    EXPECT_NEAR(shape.length(), top - bottom, 1e-13 * c.r1);
    EXPECT_GE(shape.length(), shape.width() * (1.0 - 1e-15));  // a is the longest axis
  }
}

TEST(CompositeShape, BallCentresPassBothBallsThroughTheJoiningCircle) {
  for (const ShapeCase& c : quadrature_cases()) {
    SCOPED_TRACE(c.name);
    const CompositeShape shape(c.r1, c.r2, c.gamma2);
    const std::array<Ball, 2> balls = balls_of(c.r1, c.r2, c.gamma2);
    EXPECT_NEAR(shape.ball1_centre_z(), balls[0].centre_z, 1e-14 * c.r1);
    EXPECT_NEAR(shape.ball2_centre_z(), balls[1].centre_z, 1e-14 * c.r1);
    // Closure R1 sin(gamma1) = R2 sin(gamma2), gamma1 in [0, pi/2].
    EXPECT_NEAR(c.r1 * std::sin(shape.gamma1()), c.r2 * std::sin(c.gamma2), 1e-14 * c.r1);
    EXPECT_GE(shape.gamma1(), 0.0);
    EXPECT_LE(shape.gamma1(), pi / 2.0);
  }
}

// ---------------------------------------------------------------------------------------------------------
// The paper's formulas as printed, written out here to show which are right.

TEST(CompositeShape, PaperEquation26AsPrintedGivesTheMomentsAboutTheDiscCentre) {
  for (const ShapeCase& c : quadrature_cases()) {
    SCOPED_TRACE(c.name);
    const CompositeShape shape(c.r1, c.r2, c.gamma2);
    const double c1 = std::cos(shape.gamma1());
    const double c2 = std::cos(c.gamma2);
    const double i1_printed =
        pi * std::pow(c.r1, 5) / 60.0 * (1 + c1) * (16 + 29 * c1 + 11 * c1 * c1 - std::pow(c1, 3) + std::pow(c1, 4)) +
        pi * std::pow(c.r2, 5) / 60.0 * (1 - c2) * (16 - 29 * c2 + 11 * c2 * c2 + std::pow(c2, 3) + std::pow(c2, 4));
    const double i3_printed = pi * std::pow(c.r1, 5) / 30.0 * (1 + c1) *
                                  (8 + 7 * c1 - 7 * c1 * c1 - 3 * std::pow(c1, 3) + 3 * std::pow(c1, 4)) +
                              pi * std::pow(c.r2, 5) / 30.0 * (1 - c2) *
                                  (8 - 7 * c2 - 7 * c2 * c2 + 3 * std::pow(c2, 3) + 3 * std::pow(c2, 4));
    const std::array<Ball, 2> balls = balls_of(c.r1, c.r2, c.gamma2);
    const double i1_disc =
        integrate_over_slices(balls, [](double z, double rr) { return pi * rr * rr / 4.0 + pi * rr * z * z; });
    const double i3_disc = integrate_over_slices(balls, [](double, double rr) { return pi * rr * rr / 2.0; });
    EXPECT_LE(relative_error(i1_printed, i1_disc, 0.0), 1e-9);
    EXPECT_LE(relative_error(i3_printed, i3_disc, 0.0), 1e-9);
  }
}

TEST(CompositeShape, PaperEquation23aAsPrintedPutsASphereCentreAboveTheDiscInsteadOfBelow) {
  // Eq. 2.3a as printed, for the full sphere (gamma1 = 0, M1 = 4/3 pi R^3, R = 1): z1 = +1.
  const double c1 = 1.0;
  const double z1_printed = pi / (4.0 / 3.0 * pi) * (0.25 + 2.0 / 3.0 * c1 + 0.5 * c1 * c1 - std::pow(c1, 4) / 12.0);
  EXPECT_NEAR(z1_printed, 1.0, 1e-15);
  EXPECT_NEAR(CompositeShape::sphere(1.0).z_cm(), -1.0, 1e-15);
  EXPECT_NEAR(quadrature_properties(1.0, 0.5, 0.0).z_cm, -1.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------------------
// SPEC §1 reference values and limits.

struct ReferenceRow {
  double gamma2, gamma1, volume, z_cm, inertia_transverse, inertia_axial, length, corey, mps, wadell;
};

TEST(CompositeShape, HalfRadiusSeriesReproducesTheSpecReferenceTableToThePrintedDigits) {
  // R1 = 1, R2 = 1/2, rho = 1, gamma2 = k pi / 8; tolerances half a unit of the last printed digit.
  const std::vector<ReferenceRow> rows = {
      {0.0, 0.0, 4.188790, -1.000000, 1.675516, 1.675516, 2.0000, 1.0000, 1.0000, 1.0000},
      {4.0 * pi / 8.0, 0.5236, 4.396719, -0.814459, 1.924321, 1.697152, 2.3660, 0.9194, 0.9455, 0.8591},
      {5.0 * pi / 8.0, 0.4802, 4.554870, -0.791098, 2.183263, 1.715950, 2.5783, 0.8807, 0.9188, 0.7977},
      {pi, 0.0, 4.712389, -0.833333, 2.775074, 1.727876, 3.0000, 0.8165, 0.8736, 0.6934},
  };
  for (const ReferenceRow& row : rows) {
    SCOPED_TRACE("gamma2 = " + std::to_string(row.gamma2));
    const CompositeShape shape(1.0, 0.5, row.gamma2);
    const Vec3 inertia = shape.inertia_cm(1.0);
    const ShapeFactors factors = shape.shape_factors();
    EXPECT_NEAR(shape.gamma1(), row.gamma1, 0.5e-4);
    EXPECT_NEAR(shape.volume(), row.volume, 0.5e-6);
    EXPECT_NEAR(shape.z_cm(), row.z_cm, 0.5e-6);
    EXPECT_NEAR(inertia.x, row.inertia_transverse, 0.5e-6);
    EXPECT_NEAR(inertia.y, row.inertia_transverse, 0.5e-6);
    EXPECT_NEAR(inertia.z, row.inertia_axial, 0.5e-6);
    EXPECT_NEAR(shape.length(), row.length, 0.5e-4);
    EXPECT_NEAR(factors.corey, row.corey, 0.5e-4);
    EXPECT_NEAR(factors.mps, row.mps, 0.5e-4);
    EXPECT_NEAR(factors.wadell_operational, row.wadell, 0.5e-4);
  }
}

TEST(CompositeShape, PerfectDumbbellReproducesTheSpecReferenceRow) {
  const CompositeShape dumbbell(1.0, 1.0, pi);
  const Vec3 inertia = dumbbell.inertia_cm(1.0);
  const ShapeFactors factors = dumbbell.shape_factors();
  EXPECT_NEAR(dumbbell.gamma1(), 0.0, 1e-12);
  EXPECT_NEAR(dumbbell.volume(), 8.377580, 0.5e-6);
  EXPECT_NEAR(dumbbell.z_cm(), 0.0, 1e-15);
  EXPECT_NEAR(inertia.x, 11.7286, 0.5e-4);
  EXPECT_NEAR(inertia.z, 3.3510, 0.5e-4);
  EXPECT_NEAR(dumbbell.length(), 4.0, 1e-15);
  EXPECT_NEAR(factors.corey, 0.7071, 0.5e-4);
  EXPECT_NEAR(factors.mps, 0.7937, 0.5e-4);
  EXPECT_NEAR(factors.wadell_operational, 0.6300, 0.5e-4);
}

TEST(CompositeShape, SphereLimitHasVolumeFourThirdsPiRCubedAndInertiaTwoFifthsMRSquared) {
  const double radius = 2.5e-3;
  const double density = 2650.0;
  for (const CompositeShape& shape : {CompositeShape::sphere(radius), CompositeShape(radius, 0.5 * radius, 0.0)}) {
    SCOPED_TRACE(shape.describe());
    EXPECT_TRUE(shape.is_sphere());
    const double volume = 4.0 / 3.0 * pi * std::pow(radius, 3);
    const double mass = density * volume;
    EXPECT_NEAR(shape.volume(), volume, 1e-14 * volume);
    EXPECT_NEAR(shape.mass(density), mass, 1e-14 * mass);
    EXPECT_NEAR(shape.z_cm(), -radius, 1e-15 * radius);
    const Vec3 inertia = shape.inertia_cm(density);
    const double expected = 0.4 * mass * radius * radius;
    EXPECT_NEAR(inertia.x, expected, 1e-12 * expected);
    EXPECT_NEAR(inertia.y, expected, 1e-12 * expected);
    EXPECT_NEAR(inertia.z, expected, 1e-12 * expected);
    EXPECT_NEAR(shape.equivalent_diameter(), 2.0 * radius, 1e-14 * radius);
    EXPECT_NEAR(shape.surface_area(), 4.0 * pi * radius * radius, 1e-14 * radius * radius);
    const ShapeFactors factors = shape.shape_factors();
    EXPECT_NEAR(factors.corey, 1.0, 1e-14);
    EXPECT_NEAR(factors.mps, 1.0, 1e-14);
    EXPECT_NEAR(factors.wadell_operational, 1.0, 1e-14);
    EXPECT_NEAR(factors.wadell_true, 1.0, 1e-14);
    EXPECT_NEAR(factors.krumbein, 1.0, 1e-14);
  }
}

TEST(CompositeShape, PerfectDumbbellIsTwoTouchingBallsAboutTheirContactPoint) {
  const double radius = 1.25e-3;
  const double density = 2650.0;
  const CompositeShape dumbbell(radius, radius, pi);
  const double ball_mass = density * 4.0 / 3.0 * pi * std::pow(radius, 3);
  EXPECT_NEAR(dumbbell.mass(density), 2.0 * ball_mass, 1e-14 * ball_mass);
  EXPECT_NEAR(dumbbell.z_cm(), 0.0, 1e-15 * radius);
  EXPECT_NEAR(dumbbell.ball1_centre_z(), -radius, 1e-15 * radius);
  EXPECT_NEAR(dumbbell.ball2_centre_z(), radius, 1e-15 * radius);
  const Vec3 inertia = dumbbell.inertia_cm(density);
  // Each ball: 2/5 m R^2 about its own centre plus m R^2 for the offset R.
  const double transverse = 2.0 * (0.4 + 1.0) * ball_mass * radius * radius;
  const double axial = 2.0 * 0.4 * ball_mass * radius * radius;
  EXPECT_NEAR(inertia.x, transverse, 1e-12 * transverse);
  EXPECT_NEAR(inertia.y, transverse, 1e-12 * transverse);
  EXPECT_NEAR(inertia.z, axial, 1e-12 * axial);
  EXPECT_NEAR(dumbbell.length(), 4.0 * radius, 1e-15 * radius);
  EXPECT_NEAR(dumbbell.surface_area(), 8.0 * pi * radius * radius, 1e-14 * radius * radius);
}

TEST(CompositeShape, ShapeFactorsSpanThePaperRangesFromSphereToDumbbell) {
  // Paper §2a(ii): CSF 0.71-1, Wadell 0.63-1, MPS 0.79-1.
  const ShapeFactors dumbbell = CompositeShape(1.0, 1.0, pi).shape_factors();
  EXPECT_NEAR(dumbbell.corey, 0.71, 0.005);
  EXPECT_NEAR(dumbbell.wadell_operational, 0.63, 0.005);
  EXPECT_NEAR(dumbbell.mps, 0.79, 0.005);
  const ShapeFactors sphere = CompositeShape::sphere(1.0).shape_factors();
  EXPECT_DOUBLE_EQ(sphere.corey, 1.0);
  EXPECT_DOUBLE_EQ(sphere.wadell_operational, 1.0);
  EXPECT_DOUBLE_EQ(sphere.mps, 1.0);
}

TEST(CompositeShape, PaperFigure3ShapeFactorIsKrumbeinsNotCoreys) {
  // SPEC §1 erratum: figure 3 prints "CSF = 0.84" at gamma2 = 5pi/8 and 0.76 at gamma2 = pi (R2/R1 = 1/2).
  const ShapeFactors beach_sand = CompositeShape(1.0, 0.5, 5.0 * pi / 8.0).shape_factors();
  EXPECT_NEAR(beach_sand.corey, 0.881, 0.0005);
  EXPECT_NEAR(beach_sand.krumbein, 0.84, 0.005);
  const ShapeFactors touching = CompositeShape(1.0, 0.5, pi).shape_factors();
  EXPECT_NEAR(touching.corey, 0.816, 0.0005);
  EXPECT_NEAR(touching.krumbein, 0.76, 0.005);
}

TEST(CompositeShape, WadellTrueSphericityIsSphereAreaOverGrainArea) {
  for (const ShapeCase& c : quadrature_cases()) {
    SCOPED_TRACE(c.name);
    const CompositeShape shape(c.r1, c.r2, c.gamma2);
    const QuadratureProperties q = quadrature_properties(c.r1, c.r2, c.gamma2);
    const double d_n = std::cbrt(6.0 * q.volume / pi);
    EXPECT_NEAR(shape.shape_factors().wadell_true, pi * d_n * d_n / q.surface_area, 1e-6);
    EXPECT_LE(shape.shape_factors().wadell_true, 1.0 + 1e-12);
  }
}

TEST(CompositeShape, BeachSandSizedToASphereOfDiameterDHasTheSpecRadiiAndLength) {
  const double d = 1.1e-3;
  const CompositeShape grain = CompositeShape::with_equivalent_diameter(d, 0.5, 5.0 * pi / 8.0);
  EXPECT_NEAR(grain.volume(), pi * d * d * d / 6.0, 1e-14 * d * d * d);
  EXPECT_NEAR(grain.equivalent_diameter(), d, 1e-14 * d);
  EXPECT_NEAR(grain.r1() / d, 0.4862, 0.5e-4);
  EXPECT_NEAR(grain.r2() / d, 0.2431, 0.5e-4);
  EXPECT_NEAR(grain.length() / d, 1.2536, 0.5e-4);
  EXPECT_DOUBLE_EQ(grain.r2() / grain.r1(), 0.5);
  EXPECT_DOUBLE_EQ(grain.gamma2(), 5.0 * pi / 8.0);
}

TEST(CompositeShape, ScalingMultipliesLengthsByTheFactorAndLeavesShapeFactorsUnchanged) {
  const CompositeShape unit(1.0, 0.5, 5.0 * pi / 8.0);
  const double f = 3.7e-3;
  const CompositeShape grain = unit.scaled(f);
  EXPECT_NEAR(grain.r1(), f, 1e-15 * f);
  EXPECT_NEAR(grain.r2(), 0.5 * f, 1e-15 * f);
  EXPECT_DOUBLE_EQ(grain.gamma1(), unit.gamma1());
  EXPECT_NEAR(grain.volume(), unit.volume() * std::pow(f, 3), 1e-14 * grain.volume());
  EXPECT_NEAR(grain.z_cm(), unit.z_cm() * f, 1e-14 * f);
  EXPECT_NEAR(grain.inertia_cm_per_density().x, unit.inertia_cm_per_density().x * std::pow(f, 5),
              1e-13 * grain.inertia_cm_per_density().x);
  EXPECT_NEAR(grain.inertia_cm_per_density().z, unit.inertia_cm_per_density().z * std::pow(f, 5),
              1e-13 * grain.inertia_cm_per_density().z);
  EXPECT_NEAR(grain.shape_factors().corey, unit.shape_factors().corey, 1e-14);
  EXPECT_NEAR(grain.shape_factors().wadell_true, unit.shape_factors().wadell_true, 1e-14);
  EXPECT_THROW(unit.scaled(0.0), std::invalid_argument);
  EXPECT_THROW(unit.scaled(-1.0), std::invalid_argument);
}

TEST(CompositeShape, InertiaAndMassScaleWithDensity) {
  const CompositeShape grain(2.5e-3, 1.25e-3, 5.0 * pi / 8.0);
  const Vec3 per_density = grain.inertia_cm_per_density();
  const Vec3 quartz = grain.inertia_cm(2650.0);
  EXPECT_DOUBLE_EQ(quartz.x, 2650.0 * per_density.x);
  EXPECT_DOUBLE_EQ(quartz.z, 2650.0 * per_density.z);
  EXPECT_DOUBLE_EQ(grain.mass(2650.0), 2650.0 * grain.volume());
}

// ---------------------------------------------------------------------------------------------------------
// Refusals and parsing.

// Expects `make` to throw std::invalid_argument whose message contains `fragment`.
void expect_refused(const std::function<void()>& make, const std::string& fragment) {
  try {
    make();
    ADD_FAILURE() << "accepted; expected a refusal mentioning '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(CompositeShape, InvalidShapesAreRefusedWithAMessageNamingTheParameter) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_refused([] { static_cast<void>(CompositeShape(1.0, 2.0, 0.5)); }, "r2");
  expect_refused([] { static_cast<void>(CompositeShape(1.0, 2.0, 0.5)); }, "r1");
  expect_refused([] { static_cast<void>(CompositeShape(0.0, 0.0, 0.5)); }, "r1");
  expect_refused([] { static_cast<void>(CompositeShape(-1.0, 0.5, 0.5)); }, "r1");
  expect_refused([nan] { static_cast<void>(CompositeShape(nan, 0.5, 0.5)); }, "r1");
  expect_refused([inf] { static_cast<void>(CompositeShape(inf, 0.5, 0.5)); }, "r1");
  expect_refused([] { static_cast<void>(CompositeShape(1.0, 0.0, 0.5)); }, "r2");
  expect_refused([] { static_cast<void>(CompositeShape(1.0, -0.5, 0.5)); }, "r2");
  expect_refused([nan] { static_cast<void>(CompositeShape(1.0, nan, 0.5)); }, "r2");
  expect_refused([] { static_cast<void>(CompositeShape(1.0, 0.5, -0.1)); }, "gamma2");
  expect_refused([] { static_cast<void>(CompositeShape(1.0, 0.5, 3.2)); }, "gamma2");
  expect_refused([nan] { static_cast<void>(CompositeShape(1.0, 0.5, nan)); }, "gamma2");
  expect_refused([] { static_cast<void>(CompositeShape::sphere(0.0)); }, "r1");
  expect_refused([] { static_cast<void>(CompositeShape::with_equivalent_diameter(-1.0, 0.5, 1.0)); }, "d_n");
  expect_refused([] { static_cast<void>(CompositeShape::with_equivalent_diameter(1.0, 1.5, 1.0)); }, "r2/r1");
  expect_refused([] { static_cast<void>(CompositeShape::with_equivalent_diameter(1.0, 0.0, 1.0)); }, "r2/r1");
}

TEST(CompositeShape, Gamma2PrintedWithARoundedPiIsTakenAsPi) {
  const CompositeShape touching(1.0, 0.5, 3.14159265359);
  EXPECT_DOUBLE_EQ(touching.gamma2(), pi);
  EXPECT_NO_THROW(CompositeShape(1.0, 0.5, pi));
  EXPECT_NO_THROW(CompositeShape(1.0, 0.5, 0.0));
}

TEST(CompositeShape, DescriptionNamesTheRadiiAndGamma2AsAMultipleOfPi) {
  const std::string text = CompositeShape(2.5e-3, 1.25e-3, 5.0 * pi / 8.0).describe();
  EXPECT_NE(text.find("r1=0.0025"), std::string::npos) << text;
  EXPECT_NE(text.find("r2=0.00125"), std::string::npos) << text;
  EXPECT_NE(text.find("gamma2=0.625pi"), std::string::npos) << text;
  EXPECT_NE(CompositeShape::sphere(1e-3).describe().find("sphere"), std::string::npos);
}

TEST(ParseAngle, ReadsRadiansAndMultiplesOfPi) {
  EXPECT_DOUBLE_EQ(parse_angle("1.9635"), 1.9635);
  EXPECT_DOUBLE_EQ(parse_angle("0"), 0.0);
  EXPECT_DOUBLE_EQ(parse_angle("+1e-1"), 0.1);
  EXPECT_DOUBLE_EQ(parse_angle("0.625pi"), 0.625 * pi);
  EXPECT_DOUBLE_EQ(parse_angle("0.625*pi"), 0.625 * pi);
  EXPECT_DOUBLE_EQ(parse_angle("5pi/8"), 5.0 * pi / 8.0);
  EXPECT_DOUBLE_EQ(parse_angle("5*pi/8"), 5.0 * pi / 8.0);
  EXPECT_DOUBLE_EQ(parse_angle("pi"), pi);
  EXPECT_DOUBLE_EQ(parse_angle("PI"), pi);
  EXPECT_DOUBLE_EQ(parse_angle("pi/2"), pi / 2.0);
  EXPECT_DOUBLE_EQ(parse_angle(" 3pi/4 "), 0.75 * pi);
  EXPECT_DOUBLE_EQ(parse_angle("-pi/2"), -pi / 2.0);
  EXPECT_DOUBLE_EQ(parse_angle("0pi"), 0.0);
}

TEST(ParseAngle, RefusesTextThatIsNotAnAngleAndQuotesIt) {
  for (const std::string text : {"-", "", " ", "abc", "1.2.3", "1,5", "5pi8", "pi/0", "pi/", "*pi", "pipi", "2 pi pi",
                                 "nan", "inf", "1e999", "pi/x", "0.625 rad", "--1", "++1"}) {
    SCOPED_TRACE("'" + text + "'");
    expect_refused([&text] { parse_angle(text); }, "'" + text + "'");
  }
}

}  // namespace
}  // namespace sheetflow
