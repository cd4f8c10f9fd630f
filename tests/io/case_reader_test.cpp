// The case reader: every key of the default case, exact round trips through the resolved case, and a
// CaseError naming the file, line and key for every bad input.
#include "sheetflow/io/case_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "sheetflow/app/default_case.hpp"
#include "sheetflow/io/state_file.hpp"
#include "sheetflow/shape/composite_shape.hpp"
#include "sheetflow/world/world_builder.hpp"
#include "temp_folder.hpp"

namespace sheetflow {
namespace {

using testing::read_text;
using testing::TempFolder;
using testing::write_text;

// Every field of two specs, exactly (the resolved case is written at full precision).
void expect_same_spec(const CaseSpec& a, const CaseSpec& b) {
  EXPECT_EQ(a.title, b.title);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.domain.length_x_m, b.domain.length_x_m);
  EXPECT_EQ(a.domain.length_y_m, b.domain.length_y_m);
  EXPECT_EQ(a.domain.height_m, b.domain.height_m);
  EXPECT_EQ(a.domain.gravity_m_per_s2, b.domain.gravity_m_per_s2);
  EXPECT_EQ(a.material.density_kg_per_m3, b.material.density_kg_per_m3);
  EXPECT_EQ(a.material.contact.normal_stiffness, b.material.contact.normal_stiffness);
  EXPECT_EQ(a.material.contact.tangential_stiffness, b.material.contact.tangential_stiffness);
  EXPECT_EQ(a.material.contact.restitution, b.material.contact.restitution);
  EXPECT_EQ(a.material.contact.friction, b.material.contact.friction);
  EXPECT_EQ(a.material.contact.tangential_damping_ratio, b.material.contact.tangential_damping_ratio);
  EXPECT_EQ(a.material.law, b.material.law);
  EXPECT_EQ(a.material.hertz.youngs_modulus, b.material.hertz.youngs_modulus);
  EXPECT_EQ(a.material.hertz.poisson_ratio, b.material.hertz.poisson_ratio);
  EXPECT_EQ(a.material.hertz.impact_speed, b.material.hertz.impact_speed);
  EXPECT_EQ(a.material.hertz.restitution, b.material.hertz.restitution);
  EXPECT_EQ(a.material.hertz.friction, b.material.hertz.friction);
  EXPECT_EQ(a.contact.hidden_cap_filter, b.contact.hidden_cap_filter);
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t i = 0; i < a.walls.size(); ++i) {
    EXPECT_EQ(a.walls[i].point_m, b.walls[i].point_m) << "wall " << i;
    EXPECT_EQ(a.walls[i].normal, b.walls[i].normal) << "wall " << i;
  }
  EXPECT_EQ(a.fixed_layer.ball_diameter_m, b.fixed_layer.ball_diameter_m);
  EXPECT_EQ(a.fixed_layer.z_m, b.fixed_layer.z_m);
  EXPECT_EQ(a.fixed_layer.spacing_m, b.fixed_layer.spacing_m);
  ASSERT_EQ(a.fixed_balls.size(), b.fixed_balls.size());
  for (std::size_t i = 0; i < a.fixed_balls.size(); ++i) {
    EXPECT_EQ(a.fixed_balls[i].position_m, b.fixed_balls[i].position_m) << "fixed ball " << i;
    EXPECT_EQ(a.fixed_balls[i].radius_m, b.fixed_balls[i].radius_m) << "fixed ball " << i;
  }
  ASSERT_EQ(a.grains.size(), b.grains.size());
  for (std::size_t i = 0; i < a.grains.size(); ++i) {
    SCOPED_TRACE("grains[" + std::to_string(i) + "]");
    const GrainGroupSpec &g = a.grains[i], &h = b.grains[i];
    EXPECT_EQ(g.count, h.count);
    EXPECT_EQ(g.shape, h.shape);
    EXPECT_EQ(g.r2_over_r1, h.r2_over_r1);
    EXPECT_EQ(g.gamma2_rad, h.gamma2_rad);
    EXPECT_EQ(g.diameter_m, h.diameter_m);
    EXPECT_EQ(g.size_distribution, h.size_distribution);
    EXPECT_EQ(g.geometric_sd, h.geometric_sd);
    EXPECT_EQ(g.truncate_sigma, h.truncate_sigma);
    EXPECT_EQ(g.sizes_file, h.sizes_file);
    EXPECT_EQ(g.sizes_from_file, h.sizes_from_file);
    EXPECT_EQ(g.placement, h.placement);
    EXPECT_EQ(g.z_min_m, h.z_min_m);
    EXPECT_EQ(g.z_max_m, h.z_max_m);
    EXPECT_EQ(g.jitter, h.jitter);
    EXPECT_EQ(g.orientation, h.orientation);
  }
  EXPECT_EQ(a.initial_state_file, b.initial_state_file);
  EXPECT_EQ(a.time.duration_s, b.time.duration_s);
  EXPECT_EQ(a.time.dt_s, b.time.dt_s);
  EXPECT_EQ(a.time.steps_per_contact, b.time.steps_per_contact);
  EXPECT_EQ(a.time.skin_fraction, b.time.skin_fraction);
  EXPECT_EQ(a.output.interval_s, b.output.interval_s);
  EXPECT_EQ(a.output.directory, b.output.directory);
}

CaseSpec round_trip(const CaseSpec& spec) {
  return read_case_text(write_case_toml(spec), "<resolved case>");
}

// The CaseError message of reading `text` as file "case.toml", or "" when it reads.
std::string case_error(const std::string& text, const std::string& base_dir = ".") {
  try {
    read_case_text(text, "case.toml", base_dir);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

// A valid case whose only [[grains]] group starts at line 1; `more` follows from line 4 on.
std::string grains_then(const std::string& more) {
  return "[[grains]]\n"
         "count = 20\n"
         "diameter_m = 0.001\n" +
         more;
}

constexpr double pi = std::numbers::pi;

TEST(CaseReader, EveryKeyOfTheDefaultCaseParses) {
  const CaseSpec c = read_case_text(app::kDefaultCaseToml, "<built-in default case>");
  EXPECT_EQ(c.title, "300 beach-sand composites settling onto a rough fixed base");
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(c.domain.length_x_m, 0.010);
  EXPECT_EQ(c.domain.length_y_m, 0.010);
  EXPECT_EQ(c.domain.height_m, 0.04);
  EXPECT_EQ(c.domain.gravity_m_per_s2, (Vec3{0.0, 0.0, -9.81}));
  EXPECT_EQ(c.material.density_kg_per_m3, 2650.0);
  EXPECT_EQ(c.material.contact.normal_stiffness, 8000.0);
  EXPECT_EQ(c.material.contact.tangential_stiffness, 2.0 / 7.0 * 8000.0);
  EXPECT_EQ(c.material.contact.restitution, 0.8);
  EXPECT_EQ(c.material.contact.friction, 0.5);
  EXPECT_TRUE(c.contact.hidden_cap_filter);
  ASSERT_EQ(c.walls.size(), 1u) << "without a walls key the bed rests on a floor at z = 0";
  EXPECT_EQ(c.walls[0].point_m, (Vec3{0.0, 0.0, 0.0}));
  EXPECT_EQ(c.walls[0].normal, (Vec3{0.0, 0.0, 1.0}));
  EXPECT_EQ(c.fixed_layer.ball_diameter_m, 0.0011);
  EXPECT_EQ(c.fixed_layer.z_m, 0.00055);
  EXPECT_EQ(c.fixed_layer.spacing_m, 0.0011) << "spacing defaults to touching balls";
  ASSERT_EQ(c.grains.size(), 1u);
  const GrainGroupSpec& g = c.grains[0];
  EXPECT_EQ(g.count, 300u);
  EXPECT_EQ(g.shape, ShapeKind::composite);
  EXPECT_EQ(g.r2_over_r1, 0.5);
  EXPECT_DOUBLE_EQ(g.gamma2_rad, 0.625 * pi);
  EXPECT_EQ(g.diameter_m, 0.0011);
  EXPECT_EQ(g.size_distribution, SizeDistribution::lognormal);
  EXPECT_EQ(g.geometric_sd, 1.25);
  EXPECT_EQ(g.truncate_sigma, 2.0);
  EXPECT_EQ(g.placement, Placement::random);
  EXPECT_EQ(g.z_min_m, 0.0013);
  EXPECT_EQ(g.z_max_m, 0.04) << "z_max_m defaults to the domain height";
  EXPECT_TRUE(c.initial_state_file.empty());
  EXPECT_EQ(c.time.duration_s, 0.35);
  EXPECT_FALSE(c.time.dt_s.has_value());
  EXPECT_EQ(c.time.steps_per_contact, 20.0);
  EXPECT_EQ(c.output.interval_s, 0.005);
  EXPECT_EQ(c.output.directory, "runs/default");
}

TEST(CaseReader, ResolvedDefaultCaseReadsBackAsTheSameSpec) {
  const CaseSpec c = read_case_text(app::kDefaultCaseToml, "<built-in default case>");
  expect_same_spec(c, round_trip(c));
}

TEST(CaseReader, AHertzMindlinCaseReadsItsModulusAndImpactSpeedAndReadsBackAsTheSameSpec) {
  const CaseSpec c = read_case_text(
      "[contact]\nlaw = \"hertz_mindlin\"\n[material]\nyoungs_modulus_Pa = 2e8\npoisson_ratio = 0.25\n"
      "impact_speed_m_per_s = 0.4\nrestitution = 0.7\nfriction = 0.4\n[[grains]]\ncount = 5\ndiameter_m = 0.001\n",
      "case.toml");
  EXPECT_EQ(c.material.law, ContactLawKind::hertz_mindlin);
  EXPECT_EQ(c.material.hertz.youngs_modulus, 2e8);
  EXPECT_EQ(c.material.hertz.poisson_ratio, 0.25);
  EXPECT_EQ(c.material.hertz.impact_speed, 0.4);
  EXPECT_EQ(c.material.hertz.restitution, 0.7);  // e and mu are the shared keys'
  EXPECT_EQ(c.material.hertz.friction, 0.4);
  expect_same_spec(c, round_trip(c));
  const std::string once = write_case_toml(c);
  EXPECT_NE(once.find("law = 'hertz_mindlin'"), std::string::npos) << once;
  EXPECT_EQ(once.find("normal_stiffness"), std::string::npos) << "the linear law's keys stay out: " << once;
  EXPECT_EQ(write_case_toml(read_case_text(once, "<resolved case>")), once);
}

TEST(CaseReader, ResolvedCaseIsAFixedPoint) {
  const CaseSpec c = read_case_text(app::kDefaultCaseToml, "<built-in default case>");
  const std::string once = write_case_toml(c);
  EXPECT_EQ(write_case_toml(read_case_text(once, "<resolved case>")), once);
}

// A case that uses every option: two grain groups (log-normal composites placed at random, file-sized
// spheres on a lattice), tilted and flat walls, a fixed layer, fixed balls and an explicit dt.
std::string every_option_case(const std::string& sizes_file) {
  return R"(title = "every option \"quoted\" and \\ back-slashed"
seed = 123456789
[domain]
length_x_m = 0.012
length_y_m = 0.009
height_m = 0.05
gravity_m_per_s2 = [0.3, -0.1, -9.8]
[material]
density_kg_per_m3 = 2500
normal_stiffness_N_per_m = 12000.5
tangential_stiffness_N_per_m = 3000.25
restitution = 0.65
friction = 0.45
tangential_damping_ratio = 0.3
[contact]
law = "linear_spring_dashpot"
hidden_cap_filter = false
[[walls]]
point_m = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[[walls]]
point_m = [0.0, 0.0, 0.05]
normal = [0.1, 0.2, -1.0]
[fixed_layer]
ball_diameter_m = 0.0009
z_m = 0.0004
spacing_m = 0.001
[[fixed_balls]]
position_m = [0.003, 0.004, 0.002]
radius_m = 0.0005
[[fixed_balls]]
position_m = [0.006, 0.001, 0.002]
radius_m = 0.00033
[[grains]]
count = 40
shape = "composite"
r2_over_r1 = 0.7
gamma2 = "5pi/8"
diameter_m = 0.0011
size_distribution = "lognormal"
geometric_sd = 1.4
truncate_sigma = 1.5
placement = "random"
z_min_m = 0.003
z_max_m = 0.02
orientation = "aligned"
[[grains]]
count = 25
shape = "sphere"
size_distribution = "file"
sizes_file = ")" +
         sizes_file + R"("
placement = "lattice"
z_min_m = 0.021
z_max_m = 0.045
jitter = 0.25
orientation = "random"
[time]
duration_s = 0.125
dt_s = 1.5e-7
steps_per_contact = 30
skin_fraction = 0.35
[output]
interval_s = 0.0025
directory = "runs/every option"
)";
}

TEST(CaseReader, CaseUsingEveryOptionReadsEveryValue) {
  TempFolder tmp;
  write_text(tmp.path() / "sizes.csv", "# sieve data\nsample,diameter_m\na,0.0006\nb,0.00075\n\nc,0.0008\n");
  write_text(tmp.path() / "case.toml", every_option_case("sizes.csv"));
  const CaseSpec c = read_case_file(tmp.file("case.toml"));
  EXPECT_EQ(c.title, "every option \"quoted\" and \\ back-slashed");
  EXPECT_EQ(c.seed, 123456789u);
  EXPECT_EQ(c.domain.gravity_m_per_s2, (Vec3{0.3, -0.1, -9.8}));
  EXPECT_EQ(c.material.density_kg_per_m3, 2500.0);
  EXPECT_EQ(c.material.contact.tangential_stiffness, 3000.25);
  EXPECT_EQ(c.material.contact.tangential_damping_ratio, 0.3);
  EXPECT_FALSE(c.contact.hidden_cap_filter);
  ASSERT_EQ(c.walls.size(), 2u);
  EXPECT_NEAR(norm(c.walls[1].normal), 1.0, 1e-15) << "wall normals are normalised";
  EXPECT_GT(c.walls[1].normal.y, 0.0);
  EXPECT_EQ(c.fixed_layer.spacing_m, 0.001);
  ASSERT_EQ(c.fixed_balls.size(), 2u);
  EXPECT_EQ(c.fixed_balls[1].radius_m, 0.00033);
  ASSERT_EQ(c.grains.size(), 2u);
  EXPECT_EQ(c.grains[0].r2_over_r1, 0.7);
  EXPECT_DOUBLE_EQ(c.grains[0].gamma2_rad, 5.0 * pi / 8.0);
  EXPECT_EQ(c.grains[0].size_distribution, SizeDistribution::lognormal);
  EXPECT_EQ(c.grains[0].geometric_sd, 1.4);
  EXPECT_EQ(c.grains[0].truncate_sigma, 1.5);
  EXPECT_EQ(c.grains[0].placement, Placement::random);
  EXPECT_EQ(c.grains[0].orientation, Orientation::aligned);
  EXPECT_EQ(c.grains[1].shape, ShapeKind::sphere);
  EXPECT_EQ(c.grains[1].size_distribution, SizeDistribution::file);
  EXPECT_EQ(c.grains[1].sizes_from_file, (std::vector<double>{0.0006, 0.00075, 0.0008}));
  EXPECT_EQ(std::filesystem::path(c.grains[1].sizes_file).lexically_normal(),
            (tmp.path() / "sizes.csv").lexically_normal())
      << "a relative sizes_file is resolved against the case file's folder";
  EXPECT_EQ(c.grains[1].jitter, 0.25);
  EXPECT_EQ(c.time.dt_s, 1.5e-7);
  EXPECT_EQ(c.time.steps_per_contact, 30.0);
  EXPECT_EQ(c.time.skin_fraction, 0.35);
  EXPECT_EQ(c.output.directory, "runs/every option");
}

TEST(CaseReader, ResolvedCaseUsingEveryOptionReadsBackAsTheSameSpec) {
  TempFolder tmp;
  write_text(tmp.path() / "sizes.csv", "diameter_m\n0.0006\n0.00075\n0.0008\n");
  write_text(tmp.path() / "case.toml", every_option_case("sizes.csv"));
  const CaseSpec c = read_case_file(tmp.file("case.toml"));
  expect_same_spec(c, round_trip(c));
}

TEST(CaseReader, ResolvedCaseOfACaseReadByARelativePathReadsBackAsTheSameSpec) {
  TempFolder tmp;
  write_text(tmp.path() / "sizes.csv", "diameter_m\n0.0006\n");
  write_text(tmp.path() / "case.toml", every_option_case("sizes.csv"));
  const auto relative = std::filesystem::relative(tmp.path() / "case.toml");
  ASSERT_TRUE(relative.is_relative());
  const CaseSpec c = read_case_file(relative.string());
  expect_same_spec(c, round_trip(c));
}

TEST(CaseReader, WallsEmptyArrayMeansNoWallsAndSurvivesTheRoundTrip) {
  const CaseSpec c = read_case_text("walls = []\n" + grains_then(""), "case.toml");
  EXPECT_TRUE(c.walls.empty());
  const CaseSpec back = round_trip(c);
  EXPECT_TRUE(back.walls.empty());
  expect_same_spec(c, back);
}

// A small state file for cases with [initial_state].
void write_small_state(const std::string& path) {
  World w;
  w.box.hi = {0.01, 0.01, 0.03};
  BodyInit init;
  init.position = {0.005, 0.005, 0.002};
  add_body(w, CompositeShape::sphere(0.0005), 2650.0, init);
  write_state_file(path, w);
}

TEST(CaseReader, ResolvedCaseWithInitialStateReadsBackAsTheSameSpec) {
  TempFolder tmp;
  write_small_state(tmp.file("final_state.csv"));
  write_text(tmp.path() / "case.toml",
             "[initial_state]\nfile = \"final_state.csv\"\n[time]\nduration_s = 0\n[output]\ndirectory = \"b\"\n");
  const CaseSpec c = read_case_file(tmp.file("case.toml"));
  EXPECT_EQ(std::filesystem::path(c.initial_state_file), tmp.path() / "final_state.csv");
  EXPECT_TRUE(c.grains.empty());
  EXPECT_EQ(c.time.duration_s, 0.0);
  expect_same_spec(c, round_trip(c));
}

TEST(CaseReader, TiltedWallNormalSurvivesRepeatedRoundTripsExactly) {
  const CaseSpec c = read_case_text(
      "[[walls]]\nnormal = [1.0, 1.0, 1.0]\n[[walls]]\nnormal = [0.3, 0.0, 0.7]\n" + grains_then(""), "case.toml");
  const CaseSpec once = round_trip(c);
  expect_same_spec(c, once);
  expect_same_spec(once, round_trip(once));
}

TEST(CaseReader, AngleAcceptsRadiansAndMultiplesOfPi) {
  const auto gamma2 = [](const std::string& value) {
    return read_case_text(grains_then("gamma2 = " + value + "\n"), "case.toml").grains[0].gamma2_rad;
  };
  EXPECT_DOUBLE_EQ(gamma2("\"0.625pi\""), 0.625 * pi);
  EXPECT_DOUBLE_EQ(gamma2("\"pi\""), pi);
  EXPECT_DOUBLE_EQ(gamma2("1.2"), 1.2);
  EXPECT_DOUBLE_EQ(gamma2("0"), 0.0);
}

// ---- refusals -------------------------------------------------------------------------------------

struct BadCase {
  const char* what;
  std::string text;
  std::vector<std::string> message_parts;  // each must appear in the CaseError message
};

void expect_refused(const BadCase& b) {
  const std::string message = case_error(b.text);
  ASSERT_FALSE(message.empty()) << b.what << ": accepted\n" << b.text;
  for (const auto& part : b.message_parts)
    EXPECT_NE(message.find(part), std::string::npos) << b.what << ": message lacks \"" << part << "\":\n  " << message;
}

TEST(CaseReader, UnknownKeyInEveryTableIsRefusedWithDidYouMean) {
  const std::vector<BadCase> cases = {
      {"top level", "titel = \"x\"\n" + grains_then(""), {"case.toml:1:", "`titel`", "did you mean `title`?"}},
      {"top-level table", grains_then("[tme]\nduration_s = 1.0\n"), {"case.toml:4:", "`tme`", "did you mean `time`?"}},
      {"domain",
       grains_then("[domain]\nlength_x = 0.01\n"),
       {"case.toml:5:", "`domain.length_x`", "did you mean `domain.length_x_m`?"}},
      {"material",
       grains_then("[material]\nfrction = 0.4\n"),
       {"case.toml:5:", "`material.frction`", "did you mean `material.friction`?"}},
      {"contact",
       grains_then("[contact]\nhidden_cap_filtre = false\n"),
       {"case.toml:5:", "`contact.hidden_cap_filtre`", "did you mean `contact.hidden_cap_filter`?"}},
      {"walls",
       grains_then("[[walls]]\nnormals = [0.0, 0.0, 1.0]\n"),
       {"case.toml:5:", "`walls[0].normals`", "did you mean `walls[0].normal`?"}},
      {"fixed_layer",
       grains_then("[fixed_layer]\nball_diameter_m = 0.001\nz = 0.0005\n"),
       {"case.toml:6:", "`fixed_layer.z`", "did you mean `fixed_layer.z_m`?"}},
      {"fixed_balls",
       grains_then("[[fixed_balls]]\nradius_m = 0.001\npositon_m = [0.0, 0.0, 0.0]\n"),
       {"case.toml:6:", "`fixed_balls[0].positon_m`", "did you mean `fixed_balls[0].position_m`?"}},
      {"grains",
       grains_then("diameter = 0.001\n"),
       {"case.toml:4:", "`grains[0].diameter`", "did you mean `grains[0].diameter_m`?"}},
      {"second grains group",
       grains_then("[[grains]]\ncount = 3\ncuont = 4\n"),
       {"case.toml:6:", "`grains[1].cuont`", "did you mean `grains[1].count`?"}},
      {"time",
       grains_then("[time]\nduration = 0.1\n"),
       {"case.toml:5:", "`time.duration`", "did you mean `time.duration_s`?"}},
      {"output",
       grains_then("[output]\ninterval = 0.01\n"),
       {"case.toml:5:", "`output.interval`", "did you mean `output.interval_s`?"}},
      {"far from every key",
       grains_then("[output]\nzzzzzzzzzz = 1\n"),
       {"case.toml:5:", "`output.zzzzzzzzzz`", "unknown key", "known keys here:", "interval_s", "directory"}},
  };
  for (const auto& b : cases) expect_refused(b);
}

TEST(CaseReader, UnknownKeyInInitialStateIsRefusedWithDidYouMean) {
  TempFolder tmp;
  write_small_state(tmp.file("final_state.csv"));
  const std::string message =
      case_error("[initial_state]\nfile = \"final_state.csv\"\nflie = \"x\"\n", tmp.path().string());
  EXPECT_NE(message.find("case.toml:3:"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean `initial_state.file`?"), std::string::npos) << message;
}

// Found by fuzzing: a name longer than the file system allows made the file test itself throw.
TEST(CaseReader, AnInitialStateNameTooLongForTheFileSystemIsAMissingStateFile) {
  const std::string name(300, 'x');
  const std::string message = case_error("[initial_state]\nfile = \"" + name + ".csv\"\n");
  EXPECT_NE(message.find("`initial_state.file`"), std::string::npos) << message;
  EXPECT_NE(message.find("no state file"), std::string::npos) << message;
}

TEST(CaseReader, WrongTypesAreRefusedNamingKeyLineAndExpectedType) {
  const std::vector<BadCase> cases = {
      {"string for a number",
       grains_then("[material]\nfriction = \"0.5\"\n"),
       {"case.toml:5:", "`material.friction`", "expected a number, got a string"}},
      {"number for a bool",
       grains_then("[contact]\nhidden_cap_filter = 1\n"),
       {"case.toml:5:", "`contact.hidden_cap_filter`", "expected true or false"}},
      {"fractional count", "[[grains]]\ncount = 20.5\n", {"case.toml:2:", "`grains[0].count`", "expected an integer"}},
      {"string count", "[[grains]]\ncount = \"20\"\n", {"case.toml:2:", "`grains[0].count`", "expected an integer"}},
      {"number for a string", "title = 3\n" + grains_then(""), {"case.toml:1:", "`title`", "expected a string"}},
      {"unknown choice",
       grains_then("shape = \"cube\"\n"),
       {"case.toml:4:", "`grains[0].shape`", "\"cube\" is not one of \"sphere\", \"composite\""}},
      {"two numbers for a vector",
       grains_then("[domain]\ngravity_m_per_s2 = [0.0, -9.81]\n"),
       {"case.toml:5:", "`domain.gravity_m_per_s2`", "three numbers"}},
      {"table for a number",
       grains_then("[time]\nduration_s = { value = 1 }\n"),
       {"case.toml:5:", "`time.duration_s`", "expected a number"}},
      {"number for a table", "domain = 3\n" + grains_then(""), {"case.toml:1:", "`domain`", "expected a table"}},
      {"table for an array of tables",
       "[grains]\ncount = 3\n",
       {"case.toml:1:", "`grains`", "expected an array of tables"}},
      {"negative seed", "seed = -1\n" + grains_then(""), {"case.toml:1:", "`seed`", "non-negative"}},
      {"bad angle text", grains_then("gamma2 = \"0.6 pie\"\n"), {"case.toml:4:", "`grains[0].gamma2`"}},
  };
  for (const auto& b : cases) expect_refused(b);
}

TEST(CaseReader, MissingGrainsAreRefused) {
  expect_refused({"no grains", "[domain]\nheight_m = 0.03\n", {"case.toml", "`grains`", "no bodies"}});
  expect_refused({"empty case", "", {"case.toml", "`grains`", "no bodies"}});
}

TEST(CaseReader, OutOfRangeValuesAreRefusedNamingKeyAndLine) {
  const std::vector<BadCase> cases = {
      {"count 0", "[[grains]]\ncount = 0\n", {"case.toml:2:", "`grains[0].count`", "between 1 and 10^7"}},
      {"count missing", "[[grains]]\ndiameter_m = 0.001\n", {"case.toml:1:", "`grains[0].count`", "missing"}},
      {"negative diameter",
       "[[grains]]\ncount = 3\ndiameter_m = -0.001\n",
       {"case.toml:3:", "`grains[0].diameter_m`", "must be positive"}},
      {"r2_over_r1 > 1", grains_then("r2_over_r1 = 1.5\n"), {"case.toml:4:", "`grains[0].r2_over_r1`", "(0, 1]"}},
      {"r2_over_r1 = 0", grains_then("r2_over_r1 = 0.0\n"), {"case.toml:4:", "`grains[0].r2_over_r1`", "(0, 1]"}},
      {"gamma2 > pi", grains_then("gamma2 = 3.2\n"), {"case.toml:4:", "`grains[0].gamma2`", "[0, pi]"}},
      {"gamma2 = 2.5pi", grains_then("gamma2 = \"2.5pi\"\n"), {"case.toml:4:", "`grains[0].gamma2`", "[0, pi]"}},
      {"negative gamma2", grains_then("gamma2 = -0.1\n"), {"case.toml:4:", "`grains[0].gamma2`", "[0, pi]"}},
      {"restitution 0", grains_then("[material]\nrestitution = 0.0\n"), {"case.toml:5:", "`material.restitution`"}},
      {"restitution 1.5", grains_then("[material]\nrestitution = 1.5\n"), {"case.toml:5:", "`material.restitution`"}},
      {"friction < 0",
       grains_then("[material]\nfriction = -0.1\n"),
       {"case.toml:5:", "`material.friction`", "[0, 10]"}},
      {"density 0",
       grains_then("[material]\ndensity_kg_per_m3 = 0\n"),
       {"case.toml:5:", "`material.density_kg_per_m3`", "must be positive"}},
      {"stiffness < 0",
       grains_then("[material]\nnormal_stiffness_N_per_m = -1\n"),
       {"case.toml:5:", "`material.normal_stiffness_N_per_m`", "must be positive"}},
      {"steps_per_contact < 20",
       grains_then("[time]\nsteps_per_contact = 19\n"),
       {"case.toml:5:", "`time.steps_per_contact`", "at least 20"}},
      {"dt_s = 0", grains_then("[time]\ndt_s = 0.0\n"), {"case.toml:5:", "`time.dt_s`", "must be positive"}},
      {"dt_s < 0", grains_then("[time]\ndt_s = -1e-6\n"), {"case.toml:5:", "`time.dt_s`", "must be positive"}},
      {"duration < 0", grains_then("[time]\nduration_s = -1.0\n"), {"case.toml:5:", "`time.duration_s`", ">= 0"}},
      {"skin 0", grains_then("[time]\nskin_fraction = 0\n"), {"case.toml:5:", "`time.skin_fraction`", "(0, 1]"}},
      {"interval 0", grains_then("[output]\ninterval_s = 0\n"), {"case.toml:5:", "`output.interval_s`", "positive"}},
      {"z_max_m above height",
       "[domain]\nheight_m = 0.02\n" + grains_then("z_max_m = 0.03\n"),
       {"case.toml:6:", "`grains[0].z_max_m`", "domain.height_m"}},
      {"z_max_m below z_min_m",
       grains_then("z_min_m = 0.01\nz_max_m = 0.005\n"),
       {"case.toml:5:", "`grains[0].z_max_m`", "above z_min_m"}},
      {"jitter > 0.5", grains_then("jitter = 0.6\n"), {"case.toml:4:", "`grains[0].jitter`", "[0, 0.5]"}},
      {"geometric_sd = 1",
       grains_then("size_distribution = \"lognormal\"\ngeometric_sd = 1.0\n"),
       {"case.toml:5:", "`grains[0].geometric_sd`", "(1, 10)"}},
      {"truncate_sigma = 0",
       grains_then("size_distribution = \"lognormal\"\ntruncate_sigma = 0\n"),
       {"case.toml:5:", "`grains[0].truncate_sigma`", "positive"}},
      {"file sizes without a file",
       "[[grains]]\ncount = 3\nsize_distribution = \"file\"\n",
       {"case.toml:1:", "`grains[0].sizes_file`", "missing"}},
      {"domain length 0",
       grains_then("[domain]\nlength_x_m = 0\n"),
       {"case.toml:5:", "`domain.length_x_m`", "positive"}},
      {"height < 0", grains_then("[domain]\nheight_m = -0.1\n"), {"case.toml:5:", "`domain.height_m`"}},
      {"zero wall normal",
       grains_then("[[walls]]\nnormal = [0, 0, 0]\n"),
       {"case.toml:5:", "`walls[0].normal`", "non-zero"}},
      {"fixed layer without diameter",
       grains_then("[fixed_layer]\nz_m = 0.001\n"),
       {"case.toml:4:", "`fixed_layer.ball_diameter_m`", "missing"}},
      {"fixed layer overlapping",
       grains_then("[fixed_layer]\nball_diameter_m = 0.001\nspacing_m = 0.0009\n"),
       {"case.toml:6:", "`fixed_layer.spacing_m`", "at least ball_diameter_m"}},
      {"fixed ball without radius",
       grains_then("[[fixed_balls]]\nposition_m = [0, 0, 0]\n"),
       {"case.toml:4:", "`fixed_balls[0].radius_m`", "missing"}},
      {"fixed ball radius 0",
       grains_then("[[fixed_balls]]\nradius_m = 0\n"),
       {"case.toml:5:", "`fixed_balls[0].radius_m`", "positive"}},
      {"initial state with grains", grains_then("[initial_state]\nfile = \"x.csv\"\n"), {"`initial_state`"}},
      {"initial state without file", "[initial_state]\n", {"case.toml:1:", "`initial_state.file`", "missing"}},
  };
  for (const auto& b : cases) expect_refused(b);
}

TEST(CaseReader, NonFiniteNumbersAreRefusedNamingTheKey) {
  const std::vector<BadCase> cases = {
      {"inf length", grains_then("[domain]\nlength_x_m = inf\n"), {"case.toml:5:", "`domain.length_x_m`", "finite"}},
      {"nan diameter", "[[grains]]\ncount = 3\ndiameter_m = nan\n", {"case.toml:3:", "`grains[0].diameter_m`"}},
      {"inf duration", grains_then("[time]\nduration_s = inf\n"), {"case.toml:5:", "`time.duration_s`", "finite"}},
      {"inf stiffness",
       grains_then("[material]\nnormal_stiffness_N_per_m = inf\n"),
       {"case.toml:5:", "`material.normal_stiffness_N_per_m`", "finite"}},
      {"inf wall point",
       grains_then("[[walls]]\npoint_m = [0, 0, -inf]\n"),
       {"case.toml:5:", "`walls[0].point_m`", "finite"}},
      {"nan fixed ball position",
       grains_then("[[fixed_balls]]\nradius_m = 0.001\nposition_m = [nan, 0, 0]\n"),
       {"case.toml:6:", "`fixed_balls[0].position_m`", "finite"}},
  };
  for (const auto& b : cases) expect_refused(b);
}

TEST(CaseReader, RestitutionThatOverdampsTheContactIsRefusedByTheReader) {
  // e <= exp(-2) has no contact duration t_c (damping ratio >= 1), so no time step can be derived.
  expect_refused(
      {"restitution 0.1", grains_then("[material]\nrestitution = 0.1\n"), {"case.toml:5:", "`material.restitution`"}});
  EXPECT_EQ(case_error(grains_then("[material]\nrestitution = 0.14\n")), "");
}

TEST(CaseReader, KeysThatDoNotApplyToTheChosenOptionsAreRefusedSayingWhy) {
  const std::vector<BadCase> cases = {
      {"composite key on a sphere",
       grains_then("shape = \"sphere\"\nr2_over_r1 = 0.5\n"),
       {"case.toml:5:", "`grains[0].r2_over_r1`", "shape = \"composite\""}},
      {"gamma2 on a sphere",
       grains_then("shape = \"sphere\"\ngamma2 = \"0.5pi\"\n"),
       {"case.toml:5:", "`grains[0].gamma2`", "shape = \"composite\""}},
      {"log-normal key on single sizes",
       grains_then("geometric_sd = 1.3\n"),
       {"case.toml:4:", "`grains[0].geometric_sd`", "size_distribution = \"lognormal\""}},
      {"sizes file on log-normal sizes",
       grains_then("size_distribution = \"lognormal\"\nsizes_file = \"s.csv\"\n"),
       {"case.toml:5:", "`grains[0].sizes_file`", "size_distribution = \"file\""}},
      {"diameter with file sizes",
       grains_then("size_distribution = \"file\"\nsizes_file = \"s.csv\"\n"),
       {"case.toml:3:", "`grains[0].diameter_m`", "size_distribution = \"file\""}},
  };
  for (const auto& b : cases) expect_refused(b);
}

TEST(CaseReader, ZMinBelowTheFloorIsRefusedNamingZMin) {
  expect_refused({"z_min_m < 0", grains_then("z_min_m = -0.001\n"), {"case.toml:4:", "`grains[0].z_min_m`"}});
}

TEST(CaseReader, MalformedTomlIsRefusedWithItsLineNumber) {
  expect_refused({"double equals", "title = \"a\"\n[[grains]]\ncount = = 3\n", {"case.toml:3:", "not valid TOML"}});
  expect_refused({"unclosed string", "[[grains]]\ncount = 3\ntitle = \"abc\n", {"case.toml:3:", "not valid TOML"}});
  expect_refused({"duplicate key", "[[grains]]\ncount = 3\ncount = 4\n", {"case.toml:3:", "not valid TOML"}});
}

TEST(CaseReader, SizesFileErrorsNameTheKeyAndTheSizesFileLine) {
  TempFolder tmp;
  write_text(tmp.path() / "sizes.csv", "diameter_m\n0.001\n-0.002\n");
  const std::string file_group = "[[grains]]\ncount = 20\nsize_distribution = \"file\"\n";
  const std::string message = case_error(file_group + "sizes_file = \"sizes.csv\"\n", tmp.path().string());
  EXPECT_NE(message.find("case.toml:4: `grains[0].sizes_file`"), std::string::npos) << message;
  EXPECT_NE(message.find((tmp.path() / "sizes.csv").string() + ":3:"), std::string::npos) << message;
  const std::string missing = case_error(file_group + "sizes_file = \"nowhere.csv\"\n", tmp.path().string());
  EXPECT_NE(missing.find("`grains[0].sizes_file`"), std::string::npos) << missing;
  EXPECT_NE(missing.find("nowhere.csv: cannot open"), std::string::npos) << missing;
}

TEST(CaseReader, MissingInitialStateFileIsRefusedNamingTheKeyAndPath) {
  TempFolder tmp;
  const std::string message = case_error("[initial_state]\nfile = \"runs/a/final_state.csv\"\n", tmp.path().string());
  EXPECT_NE(message.find("case.toml:2: `initial_state.file`"), std::string::npos) << message;
  EXPECT_NE(message.find("runs/a/final_state.csv"), std::string::npos) << message;
}

TEST(CaseReader, MissingCaseFileIsRefusedNamingThePath) {
  TempFolder tmp;
  try {
    read_case_file(tmp.file("absent.toml"));
    FAIL() << "accepted a missing case file";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.toml: cannot open"), std::string::npos) << e.what();
  }
}

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndAdjacentSwaps) {
  EXPECT_EQ(edit_distance("friction", "friction"), 0u);
  EXPECT_EQ(edit_distance("frction", "friction"), 1u);
  EXPECT_EQ(edit_distance("fricton", "friction"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("titel", "title"), 1u) << "a swap of neighbours is one edit";
  EXPECT_EQ(edit_distance("ab", "ba"), 1u);
  EXPECT_EQ(edit_distance("ca", "abc"), 3u) << "optimal string alignment edits no substring twice";
}

}  // namespace
}  // namespace sheetflow
