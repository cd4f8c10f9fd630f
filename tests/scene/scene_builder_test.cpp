// build_world and engine_setup: placement without overlap inside the region, size distributions, the
// fixed base, refusals naming the case key, and the time step from the lightest pair's contact duration.
#include "sheetflow/scene/scene_builder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>

#include "../io/temp_folder.hpp"
#include "sheetflow/dynamics/time_step.hpp"
#include "sheetflow/io/state_file.hpp"
#include "sheetflow/shape/composite_shape.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;

// A periodic box with a floor and no bodies; add groups with `group`.
CaseSpec box_case(double lx, double ly, double height) {
  CaseSpec c;
  c.domain.length_x_m = lx;
  c.domain.length_y_m = ly;
  c.domain.height_m = height;
  c.walls.push_back(WallSpec{});
  c.material.contact.tangential_stiffness = 2.0 / 7.0 * c.material.contact.normal_stiffness;
  return c;
}

GrainGroupSpec group(std::size_t count, ShapeKind shape, double d, Placement placement, double z_min, double z_max) {
  GrainGroupSpec g;
  g.count = count;
  g.shape = shape;
  g.r2_over_r1 = 0.5;
  g.gamma2_rad = shape == ShapeKind::composite ? 0.625 * pi : 0.0;
  g.diameter_m = d;
  g.placement = placement;
  g.z_min_m = z_min;
  g.z_max_m = z_max;
  return g;
}

std::string invalid_argument_message(const CaseSpec& spec) {
  try {
    build_world(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::size_t mobile_count(const World& w) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < w.bodies.size(); ++i) n += !w.bodies.frozen(i);
  return n;
}

// Largest overlap between the true surfaces (balls) of two different bodies, minimum image (m); <= 0: none.
double largest_ball_overlap(const World& w) {
  double worst = -1.0;
  for (std::size_t i = 0; i < w.balls.size(); ++i)
    for (std::size_t j = i + 1; j < w.balls.size(); ++j) {
      if (w.balls.body[i] == w.balls.body[j]) continue;
      const double gap =
          norm(w.box.minimum_image(w.balls.position[j] - w.balls.position[i])) - w.balls.radius[i] - w.balls.radius[j];
      worst = std::max(worst, -gap);
    }
  return worst;
}

double body_bounding_radius(const World& w, std::size_t i) {
  const ShapeRecord& s = w.shapes[w.bodies.shape[i]];
  return bounding_radius(s.gamma2 == 0.0 ? CompositeShape::sphere(s.r1) : CompositeShape(s.r1, s.r2, s.gamma2));
}

void expect_bodies_inside_region(const World& w, double z_min, double z_max) {
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    if (w.bodies.frozen(i)) continue;
    const Vec3& p = w.bodies.position[i];
    const double rho = body_bounding_radius(w, i);
    EXPECT_GE(p.z - rho, z_min) << "body " << i;
    EXPECT_LE(p.z + rho, z_max) << "body " << i;
    EXPECT_GE(p.x, w.box.lo.x);
    EXPECT_LT(p.x, w.box.hi.x);
    EXPECT_GE(p.y, w.box.lo.y);
    EXPECT_LT(p.y, w.box.hi.y);
  }
}

TEST(SceneBuilder, LatticePlacementPutsCountBodiesWithoutOverlapInsideTheRegion) {
  CaseSpec c = box_case(0.012, 0.011, 0.03);
  c.grains.push_back(group(90, ShapeKind::composite, 0.0011, Placement::lattice, 0.002, 0.02));
  c.grains[0].jitter = 0.3;
  const World w = build_world(c);
  EXPECT_EQ(w.bodies.size(), 90u);
  EXPECT_EQ(w.balls.size(), 180u);
  EXPECT_LT(largest_ball_overlap(w), 0.0);
  expect_bodies_inside_region(w, 0.002, 0.02);
}

TEST(SceneBuilder, RandomPlacementPutsCountBodiesWithoutOverlapInsideTheRegion) {
  CaseSpec c = box_case(0.01, 0.01, 0.03);
  c.grains.push_back(group(120, ShapeKind::composite, 0.0011, Placement::random, 0.0015, 0.025));
  c.grains[0].size_distribution = SizeDistribution::lognormal;
  const World w = build_world(c);
  EXPECT_EQ(w.bodies.size(), 120u);
  EXPECT_LT(largest_ball_overlap(w), 0.0);
  expect_bodies_inside_region(w, 0.0015, 0.025);
}

TEST(SceneBuilder, AlignedOrientationLeavesBodiesUnrotatedAndRandomRotatesThem) {
  CaseSpec c = box_case(0.008, 0.008, 0.03);
  c.grains.push_back(group(20, ShapeKind::composite, 0.0011, Placement::lattice, 0.0, 0.03));
  c.grains[0].orientation = Orientation::aligned;
  for (const Quat& q : build_world(c).bodies.orientation) EXPECT_EQ(q, (Quat{1.0, 0.0, 0.0, 0.0}));
  c.grains[0].orientation = Orientation::random;
  const World w = build_world(c);
  double mean_axis_z = 0.0;
  for (const Vec3& a : w.bodies.axis) mean_axis_z += std::abs(a.z) / 20.0;
  EXPECT_LT(mean_axis_z, 0.8) << "random orientations: the mean |cos| of the axis tilt is 1/2";
}

TEST(SceneBuilder, SameSeedGivesTheSameWorldAndAnotherSeedAnother) {
  CaseSpec c = box_case(0.008, 0.008, 0.03);
  c.grains.push_back(group(40, ShapeKind::composite, 0.0011, Placement::random, 0.0015, 0.025));
  EXPECT_EQ(build_world(c).bodies.position, build_world(c).bodies.position);
  CaseSpec d = c;
  d.seed = 2;
  EXPECT_NE(build_world(c).bodies.position, build_world(d).bodies.position);
}

TEST(SceneBuilder, MoreGrainsThanTheLatticeHoldsAreRefusedNamingTheGroupCount) {
  CaseSpec c = box_case(0.005, 0.005, 0.01);
  c.grains.push_back(group(10, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.01));
  c.grains.push_back(group(1000, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.01));
  const std::string m = invalid_argument_message(c);
  EXPECT_NE(m.find("grains[1].count: 1000 bodies do not fit"), std::string::npos) << m;
  EXPECT_NE(m.find("grains[1].z_max_m"), std::string::npos) << m;
}

TEST(SceneBuilder, MoreGrainsThanRandomPlacementFitsAreRefusedNamingTheGroupCount) {
  CaseSpec c = box_case(0.005, 0.005, 0.005);
  c.grains.push_back(group(400, ShapeKind::sphere, 0.001, Placement::random, 0.0, 0.005));
  const std::string m = invalid_argument_message(c);
  EXPECT_NE(m.find("grains[0].count: could place only"), std::string::npos) << m;
}

TEST(SceneBuilder, RandomRegionThinnerThanAGrainIsRefusedNamingZMax) {
  CaseSpec c = box_case(0.005, 0.005, 0.01);
  c.grains.push_back(group(1, ShapeKind::sphere, 0.001, Placement::random, 0.002, 0.0025));
  EXPECT_NE(invalid_argument_message(c).find("grains[0].z_max_m"), std::string::npos);
}

// Sample mean and standard deviation of ln(d_n) over the mobile bodies, d_n from each body's volume.
struct LogStats {
  double mean = 0.0, sd = 0.0, min = 0.0, max = 0.0;
};
LogStats log_diameter_stats(const World& w) {
  std::vector<double> x;
  for (std::size_t i = 0; i < w.bodies.size(); ++i)
    if (!w.bodies.frozen(i)) x.push_back(std::log(std::cbrt(6.0 * w.bodies.volume[i] / pi)));
  LogStats s;
  for (const double v : x) s.mean += v / static_cast<double>(x.size());
  for (const double v : x) s.sd += (v - s.mean) * (v - s.mean) / static_cast<double>(x.size() - 1);
  s.sd = std::sqrt(s.sd);
  s.min = *std::min_element(x.begin(), x.end());
  s.max = *std::max_element(x.begin(), x.end());
  return s;
}

// Standard deviation of a standard normal truncated to [-a, a]: sqrt(1 - 2 a phi(a) / (2 Phi(a) - 1)).
double truncated_normal_sd(double a) {
  const double phi = std::exp(-0.5 * a * a) / std::sqrt(2.0 * pi);
  return std::sqrt(1.0 - 2.0 * a * phi / std::erf(a / std::sqrt(2.0)));
}

TEST(SceneBuilder, LognormalSizesHaveTheMedianSpreadAndTruncationAsked) {
  const double d50 = 0.0011, sigma_g = 1.25, cut = 2.0;
  CaseSpec c = box_case(0.05, 0.05, 0.06);
  c.walls.clear();
  GrainGroupSpec g = group(8000, ShapeKind::composite, d50, Placement::lattice, 0.0, 0.06);
  g.size_distribution = SizeDistribution::lognormal;
  g.geometric_sd = sigma_g;
  g.truncate_sigma = cut;
  g.jitter = 0.0;
  c.grains.push_back(g);
  const LogStats s = log_diameter_stats(build_world(c));
  const double sigma = std::log(sigma_g);
  const double sd_expected = sigma * truncated_normal_sd(cut);  // 0.880 ln(1.25) = 0.196
  const double n = 8000.0;
  EXPECT_NEAR(s.mean, std::log(d50), 4.0 * sd_expected / std::sqrt(n)) << "the median is d50";
  EXPECT_NEAR(s.sd, sd_expected, 4.0 * sd_expected / std::sqrt(2.0 * n)) << "ln-sd of the truncated log-normal";
  EXPECT_GE(s.min, std::log(d50) - cut * sigma - 1e-12) << "nothing below d50 / sigma_g^2";
  EXPECT_LE(s.max, std::log(d50) + cut * sigma + 1e-12) << "nothing above d50 sigma_g^2";
  EXPECT_LT(s.min, std::log(d50) - 0.95 * cut * sigma) << "the tails reach the truncation";
  EXPECT_GT(s.max, std::log(d50) + 0.95 * cut * sigma) << "the tails reach the truncation";
}

TEST(SceneBuilder, FileSizesAreUsedInTurn) {
  CaseSpec c = box_case(0.008, 0.008, 0.03);
  GrainGroupSpec g = group(7, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.03);
  g.size_distribution = SizeDistribution::file;
  g.sizes_from_file = {0.0008, 0.0011, 0.0009};
  c.grains.push_back(g);
  const World w = build_world(c);
  ASSERT_EQ(w.bodies.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(2.0 * w.balls.radius[i], g.sizes_from_file[i % 3]) << i;
}

TEST(SceneBuilder, CompositesSizedByEquivalentDiameterHaveTheVolumeAndMassOfThatSphere) {
  CaseSpec c = box_case(0.008, 0.008, 0.03);
  GrainGroupSpec g = group(30, ShapeKind::composite, 0.0011, Placement::lattice, 0.0, 0.03);
  g.r2_over_r1 = 0.7;
  g.gamma2_rad = 0.8 * pi;
  c.grains.push_back(g);
  const World w = build_world(c);
  const double v = pi * std::pow(0.0011, 3) / 6.0;
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    EXPECT_NEAR(w.bodies.volume[i], v, 1e-12 * v);
    EXPECT_NEAR(w.bodies.mass[i], c.material.density_kg_per_m3 * v, 1e-12 * c.material.density_kg_per_m3 * v);
    const ShapeRecord& s = w.shapes[w.bodies.shape[i]];
    EXPECT_DOUBLE_EQ(s.r2 / s.r1, 0.7);
    EXPECT_DOUBLE_EQ(s.gamma2, 0.8 * pi);
    EXPECT_EQ(w.bodies.ball_count[i], 2u);
  }
}

TEST(SceneBuilder, FixedLayerTilesThePeriodicBoxWithEqualSpacing) {
  CaseSpec c = box_case(0.0105, 0.0087, 0.03);
  c.fixed_layer = {0.001, 0.0005, 0.001};
  c.grains.push_back(group(1, ShapeKind::sphere, 0.001, Placement::lattice, 0.002, 0.03));
  const World w = build_world(c);
  // floor(10.5) = 10 balls in x at 1.05 mm, floor(8.7) = 8 in y at 1.0875 mm: gaps spread evenly.
  ASSERT_EQ(w.bodies.size() - mobile_count(w), 80u);
  for (std::size_t i = 0; i < 80; ++i) {
    ASSERT_TRUE(w.bodies.frozen(i));
    const Vec3& p = w.bodies.position[i];
    EXPECT_EQ(p.z, 0.0005);
    EXPECT_NEAR(std::fmod(p.x, 0.00105), 0.000525, 1e-15) << i;
    EXPECT_NEAR(std::fmod(p.y, 0.0087 / 8.0), 0.0087 / 16.0, 1e-15) << i;
    EXPECT_DOUBLE_EQ(w.balls.radius[i], 0.0005);
  }
  // The periodic image of the first ball is one spacing from the last one of its row.
  EXPECT_NEAR(norm(w.box.minimum_image(w.bodies.position[9] - w.bodies.position[0])), 0.00105, 1e-15);
  EXPECT_NEAR(norm(w.box.minimum_image(w.bodies.position[70] - w.bodies.position[0])), 0.0087 / 8.0, 1e-15);
}

TEST(SceneBuilder, FixedLayerOfTouchingBallsFillsAWholeNumberOfDiameters) {
  // 0.011 / 0.0011 = 9.999999999999998 in floating point: still ten touching balls per row.
  CaseSpec c = box_case(0.011, 0.0121, 0.03);
  c.fixed_layer = {0.0011, 0.00055, 0.0011};
  c.grains.push_back(group(1, ShapeKind::sphere, 0.001, Placement::lattice, 0.002, 0.03));
  const World w = build_world(c);
  EXPECT_EQ(w.bodies.size() - mobile_count(w), 110u);
  EXPECT_NEAR(w.bodies.position[1].x - w.bodies.position[0].x, 0.0011, 1e-15);
}

TEST(SceneBuilder, FixedLayerWithSpacingZeroIsTouching) {
  // FixedLayerSpec documents spacing 0 as "touching (= diameter)".
  CaseSpec c = box_case(0.006, 0.006, 0.03);
  c.fixed_layer = {0.001, 0.0005, 0.0};
  c.grains.push_back(group(1, ShapeKind::sphere, 0.001, Placement::lattice, 0.002, 0.03));
  const World w = build_world(c);
  EXPECT_EQ(w.bodies.size() - mobile_count(w), 36u);
}

TEST(SceneBuilder, FixedBallsAreFrozenWhereTheCaseSaysAndOwnNoVelocity) {
  CaseSpec c = box_case(0.006, 0.006, 0.03);
  c.fixed_balls.push_back({{0.001, 0.002, 0.0004}, 0.0004});
  c.fixed_balls.push_back({{0.004, 0.002, 0.0003}, 0.0003});
  c.grains.push_back(group(4, ShapeKind::sphere, 0.001, Placement::lattice, 0.002, 0.03));
  const World w = build_world(c);
  ASSERT_EQ(w.bodies.size(), 6u);
  EXPECT_TRUE(w.bodies.frozen(0));
  EXPECT_TRUE(w.bodies.frozen(1));
  EXPECT_EQ(w.bodies.position[1], (Vec3{0.004, 0.002, 0.0003}));
  EXPECT_EQ(w.balls.radius[1], 0.0003);
  EXPECT_EQ(mobile_count(w), 4u);
}

TEST(SceneBuilder, InitialOverlapWithAFixedBallIsRefused) {
  CaseSpec c = box_case(0.006, 0.006, 0.03);
  GrainGroupSpec g = group(1, ShapeKind::sphere, 0.001, Placement::lattice, 0.001, 0.03);
  g.jitter = 0.0;
  c.grains.push_back(g);
  const Vec3 site = build_world(c).bodies.position[0];
  c.fixed_balls.push_back({site + Vec3{0.0003, 0.0, 0.0}, 0.0005});
  const std::string m = invalid_argument_message(c);
  EXPECT_NE(m.find("initial overlap between bodies 0 and 1"), std::string::npos) << m;
  EXPECT_NE(m.find("z_min_m"), std::string::npos) << m;
}

TEST(SceneBuilder, GrainGroupsSharingARegionAreRefusedAsOverlapping) {
  CaseSpec c = box_case(0.006, 0.006, 0.03);
  c.grains.push_back(group(5, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.03));
  c.grains.push_back(group(5, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.03));
  EXPECT_NE(invalid_argument_message(c).find("initial overlap"), std::string::npos);
}

TEST(SceneBuilder, BodyStartingInsideAWallIsRefused) {
  CaseSpec c = box_case(0.006, 0.006, 0.03);
  c.walls.push_back({{0.0, 0.0, 0.0015}, {0.0, 0.0, 1.0}});
  c.grains.push_back(group(1, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.03));
  EXPECT_NE(invalid_argument_message(c).find("starts inside a wall"), std::string::npos);
}

TEST(SceneBuilder, DomainNarrowerThanThreeInteractionRangesIsRefusedClearly) {
  CaseSpec c = box_case(0.0025, 0.01, 0.01);
  c.grains.push_back(group(1, ShapeKind::sphere, 0.001, Placement::random, 0.0, 0.01));
  const std::string m = invalid_argument_message(c);
  EXPECT_NE(m.find("domain too small for the neighbour search"), std::string::npos) << m;
  EXPECT_NE(m.find("periodic length in x"), std::string::npos) << m;
}

TEST(SceneBuilder, DomainTooSmallOnceTheSkinIsAddedIsRefusedBeforeRunning) {
  // 3.2 mm holds three 1.0 mm cells for the overlap check, but not three cells of d + skin = 1.2 mm.
  CaseSpec c = box_case(0.01, 0.0032, 0.01);
  c.grains.push_back(group(1, ShapeKind::sphere, 0.001, Placement::random, 0.0, 0.01));
  World w = build_world(c);
  try {
    make_simulation(c, std::move(w));
    FAIL() << "a 3.2 mm periodic length was accepted for 1.2 mm cells";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("periodic length in y"), std::string::npos) << e.what();
  }
}

// 200 spheres of 1 mm in 10 x 10 mm: 1.05e-7 m^3 of grains, packed at c = 0.6 a bed 1.75 mm deep.
CaseSpec bed_under_a_column(std::size_t slabs) {
  CaseSpec c = box_case(0.01, 0.01, 0.02);
  c.grains.push_back(group(200, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.02));
  c.fluid.emplace();
  c.fluid->column.slabs = slabs;
  c.fluid->column.slab_thickness_m = 1e-3;
  return c;
}

TEST(SceneBuilder, AFluidColumnLowerThanTheSettledBedIsRefusedNamingFluidSlabs) {
  const CaseSpec low = bed_under_a_column(1);  // 1 mm of water over a 1.75 mm bed
  try {
    make_simulation(low, build_world(low));
    FAIL() << "a 1 mm column over a 1.75 mm bed was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("fluid.slabs: the fluid column (1 slabs x 0.001 m = 0.001 m) does not cover the bed", 0), 0u) << m;
    EXPECT_NE(m.find("settle to about 0.00174533 m"), std::string::npos) << m;  // 200 (pi/6) d^3 / (1e-4 m^2 x 0.6)
    EXPECT_NE(m.find("Raise fluid.slabs to at least 3"), std::string::npos) << m;
  }
  const CaseSpec covered = bed_under_a_column(2);  // 2 mm: just above the bed
  EXPECT_NO_THROW(make_simulation(covered, build_world(covered)));
}

TEST(SceneBuilder, TimeStepIsContactDurationOfTheTwoLightestMobileBodiesOverStepsPerContact) {
  CaseSpec c = box_case(0.012, 0.012, 0.03);
  c.fixed_layer = {0.0004, 0.0002, 0.0004};  // fixed balls lighter than any grain: must not count
  GrainGroupSpec big = group(30, ShapeKind::composite, 0.0011, Placement::lattice, 0.002, 0.015);
  big.size_distribution = SizeDistribution::lognormal;
  c.grains.push_back(big);
  c.grains.push_back(group(2, ShapeKind::sphere, 0.0007, Placement::lattice, 0.016, 0.03));
  c.time.steps_per_contact = 25.0;
  c.material.contact.restitution = 0.7;
  const World w = build_world(c);
  std::vector<double> mobile_masses;
  for (std::size_t i = 0; i < w.bodies.size(); ++i)
    if (!w.bodies.frozen(i)) mobile_masses.push_back(w.bodies.mass[i]);
  std::sort(mobile_masses.begin(), mobile_masses.end());
  const double m_star = mobile_masses[0] * mobile_masses[1] / (mobile_masses[0] + mobile_masses[1]);
  const EngineSetup s = engine_setup(c, w);
  EXPECT_DOUBLE_EQ(s.lightest_pair_mass_kg, m_star);
  const double tc = contact_duration(c.material.contact.normal_stiffness, 0.7, m_star);
  EXPECT_DOUBLE_EQ(s.time_step.contact_duration, tc);
  EXPECT_DOUBLE_EQ(s.time_step.dt, tc / 25.0);
  EXPECT_DOUBLE_EQ(s.options.dt, tc / 25.0);
  // The skin is a fraction of the mean diameter of the sphere of equal mass, over the grains only.
  double sum_d = 0.0;
  int grains = 0;
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    if (w.bodies.frozen(i)) continue;
    sum_d += std::cbrt(6.0 * w.bodies.mass[i] / (std::numbers::pi * c.material.density_kg_per_m3));
    ++grains;
  }
  EXPECT_EQ(grains, 32);
  EXPECT_NEAR(s.options.skin, c.time.skin_fraction * sum_d / grains, 1e-12 * s.options.skin);
}

TEST(SceneBuilder, ElasticContactDurationIsPiTimesRootOfReducedMassOverStiffness) {
  CaseSpec c = box_case(0.008, 0.008, 0.03);
  c.grains.push_back(group(2, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.03));
  c.material.contact.restitution = 1.0;
  const World w = build_world(c);
  const double m_star = 0.5 * w.bodies.mass[0];
  EXPECT_NEAR(engine_setup(c, w).time_step.contact_duration,
              pi * std::sqrt(m_star / c.material.contact.normal_stiffness), 1e-15);
}

TEST(SceneBuilder, ASingleBodyUsesItsOwnMassAgainstTheWall) {
  CaseSpec c = box_case(0.008, 0.008, 0.03);
  c.grains.push_back(group(1, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.03));
  const World w = build_world(c);
  EXPECT_EQ(engine_setup(c, w).lightest_pair_mass_kg, w.bodies.mass[0]);
}

TEST(SceneBuilder, UserTimeStepAboveATenthOfTheContactDurationIsRefusedNamingTimeDtS) {
  CaseSpec c = box_case(0.008, 0.008, 0.03);
  c.grains.push_back(group(10, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.03));
  const World w = build_world(c);
  const double tc = engine_setup(c, w).time_step.contact_duration;
  c.time.dt_s = tc / 12.0;
  EXPECT_EQ(engine_setup(c, w).time_step.dt, tc / 12.0);
  c.time.dt_s = tc / 9.0;
  try {
    engine_setup(c, w);
    FAIL() << "dt = t_c/9 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time.dt_s = "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exceeds t_c/10"), std::string::npos) << e.what();
  }
}

TEST(SceneBuilder, RestoredStateHasTheSavedBodiesExactly) {
  const testing::TempFolder tmp;
  const std::string path = tmp.file("final_state.csv");
  CaseSpec a = box_case(0.008, 0.008, 0.03);
  a.fixed_layer = {0.001, 0.0005, 0.001};
  a.grains.push_back(group(20, ShapeKind::composite, 0.0011, Placement::random, 0.0015, 0.025));
  World wa = build_world(a);
  for (std::size_t i = 0; i < wa.bodies.size(); ++i) {
    if (wa.bodies.frozen(i)) continue;
    wa.bodies.velocity[i] = {0.01 * static_cast<double>(i), -0.02, 0.003};
    wa.bodies.angular_momentum[i] = {1e-12 * static_cast<double>(i), -3e-12, 7e-13};
  }
  update_derived_state(wa);
  wa.time = 0.25;
  write_state_file(path, wa);
  CaseSpec b = box_case(0.008, 0.008, 0.03);
  b.initial_state_file = path;
  const World wb = build_world(b);
  ASSERT_EQ(wb.bodies.size(), wa.bodies.size());
  ASSERT_EQ(wb.balls.size(), wa.balls.size());
  EXPECT_EQ(wb.time, 0.25);
  for (std::size_t i = 0; i < wa.bodies.size(); ++i) {
    SCOPED_TRACE("body " + std::to_string(i));
    EXPECT_EQ(wb.bodies.frozen(i), wa.bodies.frozen(i));
    EXPECT_EQ(wb.bodies.position[i], wa.bodies.position[i]);
    EXPECT_EQ(wb.bodies.velocity[i], wa.bodies.velocity[i]);
    EXPECT_EQ(wb.bodies.orientation[i], wa.bodies.orientation[i]);
    EXPECT_EQ(wb.bodies.angular_momentum[i], wa.bodies.angular_momentum[i]);
    EXPECT_EQ(wb.bodies.angular_velocity[i], wa.bodies.angular_velocity[i]);
    EXPECT_EQ(wb.bodies.mass[i], wa.bodies.mass[i]);
    EXPECT_EQ(wb.bodies.inv_inertia[i], wa.bodies.inv_inertia[i]);
  }
  for (std::size_t k = 0; k < wa.balls.size(); ++k) EXPECT_EQ(wb.balls.radius[k], wa.balls.radius[k]) << k;
}

// Format v2 held every body's angular momentum in its body frame; a grain (I1 = I2) now carries its own in the
// world frame (Bodies). A v2 file's spinning spheres must spin as saved.
TEST(SceneBuilder, SpheresOfAVersion2StateFileSpinAsTheySpunWhenSaved) {
  const testing::TempFolder tmp;
  CaseSpec a = box_case(0.008, 0.008, 0.03);
  a.grains.push_back(group(8, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.03));
  World wa = build_world(a);
  for (std::size_t i = 0; i < wa.bodies.size(); ++i) {
    const double t = 0.3 + static_cast<double>(i);
    wa.bodies.orientation[i] = normalized(Quat{std::cos(t), std::sin(t), 0.5 * std::cos(2.0 * t), -0.7});
    wa.bodies.angular_momentum[i] = {2e-12 * t, -3e-12, 7e-13 * t};  // world frame
  }
  update_derived_state(wa);
  write_state_file(tmp.file("v3.csv"), wa);
  // The same state as v2 wrote it: L in the body frame, R(q)^T L_world.
  std::ifstream in(tmp.file("v3.csv"));
  std::string line, v2;
  std::size_t body = 0;
  bool rows = false;
  while (std::getline(in, line)) {
    if (line == "# sheetflow state v3") line = "# sheetflow state v2";
    else if (line.rfind("r1_m,", 0) == 0) {
      line.replace(line.find("Lx_kg"), std::string::npos, "Lx_body_kg_m2_per_s,Ly_body_kg_m2_per_s,Lz_body_kg_m2_per_s");
      rows = true;
    } else if (rows) {
      std::size_t cut = line.size();
      for (int k = 0; k < 3; ++k) cut = line.rfind(',', cut - 1);
      const Vec3 l = rotate_inverse(wa.bodies.orientation[body], wa.bodies.angular_momentum[body]);
      char buf[128];
      std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g", l.x, l.y, l.z);
      line = line.substr(0, cut) + buf;
      ++body;
    }
    v2 += line + "\n";
  }
  ASSERT_EQ(body, wa.bodies.size());
  std::ofstream(tmp.file("v2.csv")) << v2;
  CaseSpec b = box_case(0.008, 0.008, 0.03);
  b.initial_state_file = tmp.file("v2.csv");
  const World wb = build_world(b);
  ASSERT_EQ(wb.bodies.size(), wa.bodies.size());
  for (std::size_t i = 0; i < wa.bodies.size(); ++i) {
    SCOPED_TRACE("body " + std::to_string(i));
    ASSERT_TRUE(wb.bodies.axisymmetric(i));
    const Vec3 l = wa.bodies.angular_momentum[i], w = wa.bodies.angular_velocity[i];
    EXPECT_LT(norm(wb.bodies.angular_momentum[i] - l), 1e-15 * norm(l));
    EXPECT_LT(norm(wb.bodies.angular_velocity[i] - w), 1e-15 * norm(w));
    EXPECT_GT(norm(l - rotate_inverse(wa.bodies.orientation[i], l)), 1e-13) << "the orientation is not trivial";
  }
}

TEST(SceneBuilder, InitialStateFromAnotherBoxSizeIsRefusedNamingInitialStateFile) {
  const testing::TempFolder tmp;
  const std::string path = tmp.file("final_state.csv");
  CaseSpec a = box_case(0.008, 0.008, 0.03);
  a.grains.push_back(group(3, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.03));
  write_state_file(path, build_world(a));
  CaseSpec b = box_case(0.009, 0.008, 0.03);
  b.initial_state_file = path;
  const std::string m = invalid_argument_message(b);
  EXPECT_NE(m.find("initial_state.file"), std::string::npos) << m;
  EXPECT_NE(m.find("[domain]"), std::string::npos) << m;
}

TEST(SceneBuilder, DamagedInitialStateIsRefusedNamingInitialStateFileAndTheLine) {
  const testing::TempFolder tmp;
  const std::string path = tmp.file("final_state.csv");
  CaseSpec a = box_case(0.008, 0.008, 0.03);
  a.grains.push_back(group(3, ShapeKind::sphere, 0.001, Placement::lattice, 0.0, 0.03));
  write_state_file(path, build_world(a));
  std::string text = testing::read_text(path);
  text.resize(text.size() - 30);  // a row cut short, as by a full disk
  testing::write_text(path, text);
  CaseSpec b = box_case(0.008, 0.008, 0.03);
  b.initial_state_file = path;
  const std::string m = invalid_argument_message(b);
  EXPECT_NE(m.find("initial_state.file: " + path + ":8: "), std::string::npos) << m;
}

}  // namespace
}  // namespace sheetflow
