// docs/ERRORS.md, case file and CSV readers: every row of its tables, the bad input it names and the whole
// message it documents, compared exactly (the case file is read as "case.toml"; paths inside messages are
// built from the test's temporary folder). One test per table of the catalogue.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/sizes_csv.hpp"
#include "sheetflow/io/state_file.hpp"
#include "sheetflow/shape/composite_shape.hpp"
#include "sheetflow/world/world_builder.hpp"
#include "temp_folder.hpp"

namespace sheetflow {
namespace {

using testing::read_text;
using testing::TempFolder;
using testing::write_text;

// One row of a catalogue table: a case file and the whole message it is refused with.
struct Row {
  std::string text;
  std::string message;
};

// The CaseError message of reading `text` as "case.toml" from `base_dir`, or "<accepted>".
std::string case_error(const std::string& text, const std::string& base_dir = ".") {
  try {
    read_case_text(text, "case.toml", base_dir);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "<accepted>";
}

void expect_rows(const std::vector<Row>& rows, const std::string& base_dir = ".") {
  for (const Row& r : rows) EXPECT_EQ(case_error(r.text, base_dir), r.message) << "case file:\n" << r.text;
}

// A valid case whose only [[grains]] group fills lines 1-3; `more` follows from line 4 on.
std::string grains_then(const std::string& more) {
  return "[[grains]]\ncount = 20\ndiameter_m = 0.001\n" + more;
}

// A fluid with a sine free stream (lines 1-3) and a [sheet_flow] table at line 4; `more` from line 5 on.
std::string sheet_flow_then(const std::string& more) {
  return "[fluid]\n[fluid.free_stream]\nkind = \"sine\"\n[sheet_flow]\n" + more;
}

// ### Syntax, unknown keys, types

TEST(ErrorCatalogue, AMisspeltKeyIsRefusedWithTheNearestKnownKey) {
  expect_rows({
      {grains_then("[material]\nfrction = 0.4\n"),
       "case.toml:5: `material.frction`: unknown key; did you mean `material.friction`?"},
      {"titel = \"x\"\n" + grains_then(""), "case.toml:1: `titel`: unknown key; did you mean `title`?"},
      {grains_then("[tme]\nduration_s = 1.0\n"), "case.toml:4: `tme`: unknown key; did you mean `time`?"},
      {grains_then("diameter = 0.001\n"),
       "case.toml:4: `grains[0].diameter`: unknown key; did you mean `grains[0].diameter_m`?"},
      {"[fluid]\nslab = 40\n", "case.toml:2: `fluid.slab`: unknown key; did you mean `fluid.slabs`?"},
      {"[fluid]\n[fluid.free_stream]\nkind = \"sine\"\nperiode_s = 1\n",
       "case.toml:4: `fluid.free_stream.periode_s`: unknown key; did you mean `fluid.free_stream.period_s`?"},
      {sheet_flow_then("period = 5\n"),
       "case.toml:5: `sheet_flow.period`: unknown key; did you mean `sheet_flow.periods`?"},
  });
}

TEST(ErrorCatalogue, AnUnknownKeyFarFromEveryKnownKeyIsRefusedListingTheKnownKeys) {
  expect_rows({
      {grains_then("[output]\nzzzzzzzzzz = 1\n"),
       "case.toml:5: `output.zzzzzzzzzz`: unknown key; known keys here: directory, interval_s, snapshot_interval_s"},
  });
}

TEST(ErrorCatalogue, AValueOfTheWrongTypeIsRefusedNamingTheTypeExpected) {
  expect_rows({
      {grains_then("[material]\nfriction = \"0.5\"\n"),
       "case.toml:5: `material.friction`: expected a number, got a string"},
      {grains_then("[time]\nduration_s = { value = 1 }\n"),
       "case.toml:5: `time.duration_s`: expected a number, got a table"},
      {grains_then("[domain]\nlength_x_m = inf\n"),
       "case.toml:5: `domain.length_x_m`: must be a finite number (TOML's inf and nan are not allowed)"},
      {"[[grains]]\ncount = 3\ndiameter_m = nan\n",
       "case.toml:3: `grains[0].diameter_m`: must be a finite number (TOML's inf and nan are not allowed)"},
      {"[[grains]]\ncount = 20.5\n", "case.toml:2: `grains[0].count`: expected an integer"},
      {"[[grains]]\ncount = \"20\"\n", "case.toml:2: `grains[0].count`: expected an integer"},
      {"seed = 1.5\n" + grains_then(""), "case.toml:1: `seed`: expected an integer"},
      {"title = 3\n" + grains_then(""), "case.toml:1: `title`: expected a string (in quotes)"},
      {grains_then("[output]\ndirectory = 3\n"), "case.toml:5: `output.directory`: expected a string (in quotes)"},
      {grains_then("[contact]\nhidden_cap_filter = 1\n"),
       "case.toml:5: `contact.hidden_cap_filter`: expected true or false"},
      {grains_then("shape = \"cube\"\n"),
       "case.toml:4: `grains[0].shape`: \"cube\" is not one of \"sphere\", \"composite\""},
      {grains_then("placement = \"grid\"\n"),
       "case.toml:4: `grains[0].placement`: \"grid\" is not one of \"lattice\", \"random\""},
      {grains_then("[domain]\ngravity_m_per_s2 = [0.0, -9.81]\n"),
       "case.toml:5: `domain.gravity_m_per_s2`: expected an array of three numbers, e.g. [0.0, 0.0, -9.81]"},
      {grains_then("[[walls]]\npoint_m = [0, 0, -inf]\n"),
       "case.toml:5: `walls[0].point_m`: must be three finite numbers (TOML's inf and nan are not allowed)"},
      {grains_then("[[fixed_balls]]\nradius_m = 0.001\nposition_m = [nan, 0, 0]\n"),
       "case.toml:6: `fixed_balls[0].position_m`: must be three finite numbers (TOML's inf and nan are not allowed)"},
      {"domain = 3\n" + grains_then(""), "case.toml:1: `domain`: expected a table ([domain])"},
      {"[grains]\ncount = 3\n", "case.toml:1: `grains`: expected an array of tables ([[grains]])"},
      {grains_then("gamma2 = \"0.6 pie\"\n"),
       "case.toml:4: `grains[0].gamma2`: angle '0.6 pie' is neither radians nor a multiple of pi; write e.g. 1.9635, "
       "0.625pi, 0.625*pi, 5pi/8 or pi"},
  });
}

TEST(ErrorCatalogue, AMissingOrMalformedCaseFileIsRefusedWithItsLineAndColumn) {
  TempFolder tmp;
  try {
    read_case_file(tmp.file("case.toml"));
    ADD_FAILURE() << "a missing case file was read";
  } catch (const CaseError& e) {
    EXPECT_EQ(std::string(e.what()),
              tmp.file("case.toml") + ": cannot open the case file (does it exist and is it readable?)");
  }
  expect_rows({
      {"title = \"a\"\n[[grains]]\ncount = = 3\n",
       "case.toml:3:9: not valid TOML: Error while parsing value: could not determine value type"},
      {"[[grains]]\ncount = 3\ncount = 4\n",
       "case.toml:3:9: not valid TOML: Error while parsing key-value pair: cannot redefine existing integer 'count'"},
      {"[[grains]]\ncount = 3\ntitle = \"abc\n",
       "case.toml:3:13: not valid TOML: Error while parsing string: unescaped control characters other than TAB "
       "(U+0009) are explicitly prohibited"},
  });
}

// ### Top level

TEST(ErrorCatalogue, ANegativeSeedOrACaseWithNoBodiesIsRefused) {
  const std::string no_bodies =
      ": `grains`: the case has no bodies: add a [[grains]] group or an [initial_state] (or a [fluid] for a fluid-only "
      "run)";
  expect_rows({
      {"seed = -1\n" + grains_then(""), "case.toml:1: `seed`: must be a non-negative integer"},
      {"[domain]\nheight_m = 0.03\n", "case.toml:1" + no_bodies},
      {"", "case.toml:1" + no_bodies},
  });
}

// ### [domain]

TEST(ErrorCatalogue, AZeroOrNegativeDomainSizeIsRefusedNamingTheLength) {
  expect_rows({
      {grains_then("[domain]\nlength_x_m = 0\n"), "case.toml:5: `domain.length_x_m`: must be positive (m)"},
      {grains_then("[domain]\nlength_y_m = -0.01\n"), "case.toml:5: `domain.length_y_m`: must be positive (m)"},
      {grains_then("[domain]\nheight_m = -0.1\n"), "case.toml:5: `domain.height_m`: must be positive (m)"},
      {grains_then("[domain]\ngravity_m_per_s2 = [0, 0, nan]\n"),
       "case.toml:5: `domain.gravity_m_per_s2`: must be three finite numbers (TOML's inf and nan are not allowed)"},
  });
}

// ### [material]

TEST(ErrorCatalogue, MaterialValuesOutOfRangeAreRefusedWithTheirRange) {
  const std::string restitution =
      ": `material.restitution`: must be in (0.135, 1]: at or below exp(-2) = 0.135 the normal contact is overdamped "
      "and has no contact duration to derive the time step from";
  const std::string rolling =
      ": `material.rolling_friction`: must be in [0, 1] (the rolling moment's cap over R* F_n; 0, the default, is no "
      "rolling resistance)";
  expect_rows({
      {grains_then("[material]\ndensity_kg_per_m3 = 0\n"),
       "case.toml:5: `material.density_kg_per_m3`: must be positive (kg/m^3; quartz is 2650)"},
      {grains_then("[material]\nnormal_stiffness_N_per_m = -1\n"),
       "case.toml:5: `material.normal_stiffness_N_per_m`: must be positive (N/m)"},
      {grains_then("[material]\ntangential_stiffness_N_per_m = 0\n"),
       "case.toml:5: `material.tangential_stiffness_N_per_m`: must be positive (N/m; default 2/7 of normal)"},
      {grains_then("[material]\nrestitution = 0\n"), "case.toml:5" + restitution},
      {grains_then("[material]\nrestitution = 0.1\n"), "case.toml:5" + restitution},
      {grains_then("[material]\nrestitution = 1.5\n"), "case.toml:5" + restitution},
      {grains_then("[material]\nfriction = -0.1\n"), "case.toml:5: `material.friction`: must be in [0, 10]"},
      {grains_then("[material]\nfriction = 11\n"), "case.toml:5: `material.friction`: must be in [0, 10]"},
      {grains_then("[material]\ntangential_damping_ratio = -0.5\n"),
       "case.toml:5: `material.tangential_damping_ratio`: must be >= 0"},
      {grains_then("[material]\nrolling_friction = 1.5\n"), "case.toml:5" + rolling},
      {grains_then("[material]\nrolling_friction = -0.01\n"), "case.toml:5" + rolling},
  });
}

// ### The Hertz-Mindlin law's [material] keys

TEST(ErrorCatalogue, EachLawsMaterialKeysAreRefusedWithTheOtherLawAndOutOfRange) {
  const std::string hertz = "[contact]\nlaw = \"hertz_mindlin\"\n[material]\n";  // lines 4-6; the key at 7
  const std::string linear_only =
      "applies to contact.law = \"linear_spring_dashpot\"; the Hertz law's stiffness comes from youngs_modulus_Pa "
      "and poisson_ratio";
  expect_rows({
      {grains_then(hertz + "normal_stiffness_N_per_m = 9000\n"),
       "case.toml:7: `material.normal_stiffness_N_per_m`: " + linear_only},
      {grains_then(hertz + "tangential_damping_ratio = 0.5\n"),
       "case.toml:7: `material.tangential_damping_ratio`: " + linear_only},
      {grains_then(hertz + "rolling_friction = 0.1\n"),
       "case.toml:7: `material.rolling_friction`: is not available with contact.law = \"hertz_mindlin\" (rolling "
       "resistance is a sensitivity of the linear law); remove it or use the linear law"},
      {grains_then("[material]\nyoungs_modulus_Pa = 1e8\n"),
       "case.toml:5: `material.youngs_modulus_Pa`: applies to contact.law = \"hertz_mindlin\"; set it there, or "
       "remove it"},
      {grains_then(hertz + "youngs_modulus_Pa = 0\n"),
       "case.toml:7: `material.youngs_modulus_Pa`: must be positive (Pa; quartz 7e10, DEM runs often 1e7-1e9)"},
      {grains_then(hertz + "poisson_ratio = 0.5\n"), "case.toml:7: `material.poisson_ratio`: must be in [0, 0.5)"},
      {grains_then(hertz + "impact_speed_m_per_s = 0\n"),
       "case.toml:7: `material.impact_speed_m_per_s`: must be in (0, 100] m/s: the fastest normal impact the time "
       "step must resolve"},
      {grains_then(hertz + "restitution = 0.05\n"),
       "case.toml:7: `material.restitution`: must be in (0.1, 1] for the Hertz law"},
  });
}

// ### [contact], [[walls]], [fixed_layer], [fixed_row], [[fixed_balls]]

TEST(ErrorCatalogue, ContactWallAndFixedBaseValuesThatAreMissingOrOutOfRangeAreRefused) {
  expect_rows({
      {grains_then("[contact]\nlaw = \"hertz\"\n"),
       "case.toml:5: `contact.law`: \"hertz\" is not one of \"linear_spring_dashpot\", \"hertz_mindlin\""},
      {grains_then("[[walls]]\nnormal = [0, 0, 0]\n"),
       "case.toml:5: `walls[0].normal`: must be a non-zero vector (it is normalised)"},
      {grains_then("[fixed_layer]\nz_m = 0.001\n"),
       "case.toml:4: `fixed_layer.ball_diameter_m`: missing required number"},
      {grains_then("[fixed_layer]\nball_diameter_m = 0\n"),
       "case.toml:5: `fixed_layer.ball_diameter_m`: must be positive (m)"},
      {grains_then("[fixed_layer]\nball_diameter_m = -0.001\n"),
       "case.toml:5: `fixed_layer.ball_diameter_m`: must be positive (m)"},
      {grains_then("[fixed_layer]\nball_diameter_m = 0.001\nspacing_m = 0.0009\n"),
       "case.toml:6: `fixed_layer.spacing_m`: must be at least ball_diameter_m (fixed balls may not overlap)"},
      {grains_then("[fixed_row]\nx_m = 0.001\n"), "case.toml:4: `fixed_row.ball_diameter_m`: missing required number"},
      {grains_then("[fixed_row]\nball_diameter_m = -0.001\n"),
       "case.toml:5: `fixed_row.ball_diameter_m`: must be positive (m)"},
      {grains_then("[fixed_row]\nball_diameter_m = 0.001\nx_m = 0.01\n"),
       "case.toml:6: `fixed_row.x_m`: must lie in [0, domain.length_x_m)"},
      {grains_then("[[fixed_balls]]\nposition_m = [0, 0, 0]\n"),
       "case.toml:4: `fixed_balls[0].radius_m`: missing required number"},
      {grains_then("[[fixed_balls]]\nradius_m = 0\n"), "case.toml:5: `fixed_balls[0].radius_m`: must be positive (m)"},
      {grains_then("[[fixed_balls]]\nradius_m = -0.0005\n"),
       "case.toml:5: `fixed_balls[0].radius_m`: must be positive (m)"},
  });
}

// ### [[grains]]

TEST(ErrorCatalogue, GrainGroupValuesThatAreMissingOutOfRangeOrMisappliedAreRefused) {
  const std::string gamma2 =
      "case.toml:4: `grains[0].gamma2`: must be in [0, pi] (radians, or a string like \"0.625pi\")";
  const std::string ratio = "case.toml:4: `grains[0].r2_over_r1`: must be in (0, 1] (R2 <= R1)";
  const std::string diameter = ": `grains[0].diameter_m`: must be positive (m): the volume-equivalent diameter d_n";
  expect_rows({
      {"[[grains]]\ndiameter_m = 0.001\n", "case.toml:1: `grains[0].count`: missing: how many bodies this group has"},
      {"[[grains]]\ncount = 0\n", "case.toml:2: `grains[0].count`: must be between 1 and 10^7"},
      {"[[grains]]\ncount = 10000001\n", "case.toml:2: `grains[0].count`: must be between 1 and 10^7"},
      {"[[grains]]\ncount = 3\ndiameter_m = 0\n", "case.toml:3" + diameter},
      {"[[grains]]\ncount = 3\ndiameter_m = -0.001\n", "case.toml:3" + diameter},
      {"[[grains]]\ncount = 3\nr1_m = 0\n",
       "case.toml:3: `grains[0].r1_m`: must be positive (m): the radius of the larger ball"},
      {"[[grains]]\ncount = 3\nsize_distribution = \"lognormal\"\nr1_m = 0.0005\n",
       "case.toml:4: `grains[0].r1_m`: sizes every body alike; it cannot be combined with a size distribution"},
      {grains_then("r1_m = 0.0005\n"),
       "case.toml:3: `grains[0].diameter_m`: cannot be given together with r1_m; keep one way of sizing the grains"},
      {grains_then("size_distribution = \"file\"\nsizes_file = \"s.csv\"\n"),
       "case.toml:3: `grains[0].diameter_m`: is not used with size_distribution = \"file\" (the file gives every "
       "diameter); remove it"},
      {grains_then("r2_over_r1 = 1.5\n"), ratio},
      {grains_then("r2_over_r1 = 0.0\n"), ratio},
      {grains_then("gamma2 = 3.2\n"), gamma2},
      {grains_then("gamma2 = \"2.5pi\"\n"), gamma2},
      {grains_then("gamma2 = -0.1\n"), gamma2},
      {grains_then("shape = \"sphere\"\nr2_over_r1 = 0.5\n"),
       "case.toml:5: `grains[0].r2_over_r1`: applies only to shape = \"composite\"; remove it or set shape = "
       "\"composite\""},
      {grains_then("shape = \"sphere\"\ngamma2 = \"0.5pi\"\n"),
       "case.toml:5: `grains[0].gamma2`: applies only to shape = \"composite\"; remove it or set shape = "
       "\"composite\""},
      {grains_then("geometric_sd = 1.3\n"),
       "case.toml:4: `grains[0].geometric_sd`: applies only to size_distribution = \"lognormal\"; remove it or change "
       "the distribution"},
      {grains_then("truncate_sigma = 2\n"),
       "case.toml:4: `grains[0].truncate_sigma`: applies only to size_distribution = \"lognormal\"; remove it or "
       "change "
       "the distribution"},
      {grains_then("size_distribution = \"lognormal\"\ngeometric_sd = 1.0\n"),
       "case.toml:5: `grains[0].geometric_sd`: must be in (1, 10)"},
      {grains_then("size_distribution = \"lognormal\"\ngeometric_sd = 10\n"),
       "case.toml:5: `grains[0].geometric_sd`: must be in (1, 10)"},
      {grains_then("size_distribution = \"lognormal\"\ntruncate_sigma = 0\n"),
       "case.toml:5: `grains[0].truncate_sigma`: must be positive"},
      {grains_then("size_distribution = \"lognormal\"\nsizes_file = \"s.csv\"\n"),
       "case.toml:5: `grains[0].sizes_file`: applies only to size_distribution = \"file\"; remove it or change the "
       "distribution"},
      {"[[grains]]\ncount = 3\nsize_distribution = \"file\"\n",
       "case.toml:1: `grains[0].sizes_file`: missing: size_distribution = \"file\" needs a CSV path"},
      {grains_then("z_min_m = 0.01\nz_max_m = 0.005\n"), "case.toml:5: `grains[0].z_max_m`: must be above z_min_m"},
      {grains_then("z_min_m = -0.001\n"),
       "case.toml:4: `grains[0].z_min_m`: the region must lie inside [0, domain.height_m]"},
      {"[domain]\nheight_m = 0.02\n" + grains_then("z_max_m = 0.03\n"),
       "case.toml:6: `grains[0].z_max_m`: the region must lie inside [0, domain.height_m]"},
      {grains_then("jitter = 0.6\n"),
       "case.toml:4: `grains[0].jitter`: must be in [0, 0.5] (fraction of the lattice spacing)"},
      {grains_then("jitter = -0.1\n"),
       "case.toml:4: `grains[0].jitter`: must be in [0, 0.5] (fraction of the lattice spacing)"},
  });
}

// ### [[grains]] sizes_file, and the "Sizes file" table as reported under it

TEST(ErrorCatalogue, ASizesFileThatIsMissingOrMalformedIsRefusedUnderGrainsSizesFile) {
  TempFolder tmp;
  const std::string base = tmp.path().string();
  const std::string file = tmp.file("sizes.csv");
  const std::string key = "case.toml:4: `grains[0].sizes_file`: ";
  const std::string group = "[[grains]]\ncount = 20\nsize_distribution = \"file\"\nsizes_file = \"";
  EXPECT_EQ(case_error(group + "nowhere.csv\"\n", base),
            key + tmp.file("nowhere.csv") + ": cannot open the sizes file");
  std::filesystem::create_directories(tmp.path() / "folder");
  EXPECT_EQ(case_error(group + "folder\"\n", base),
            key + tmp.file("folder") + ": cannot read the sizes file: it is a folder");
  const struct {
    std::string csv, message;
  } rows[] = {
      {"diameter_m\n0.001\n-0.002\n", file + ":3: `-0.002` is not a positive finite diameter in metres"},
      {"diameter_m\n0.001\nnan\n", file + ":3: `nan` is not a positive finite diameter in metres"},
      {"# sieve\nd_m\n0.001\n", file + ":2: the header of the sizes file must have a column `diameter_m`"},
      {"", file + ": no diameters found (need a `diameter_m` header and rows)"},
  };
  for (const auto& r : rows) {
    write_text(file, r.csv);
    EXPECT_EQ(case_error(group + "sizes.csv\"\n", base), key + r.message) << r.csv;
  }
}

// The message of reading `csv` as the sizes file sizes.csv, or "<accepted>".
std::string sizes_error(const TempFolder& tmp, const std::string& csv) {
  write_text(tmp.path() / "sizes.csv", csv);
  try {
    read_sizes_csv(tmp.file("sizes.csv"));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "<accepted>";
}

TEST(ErrorCatalogue, TheSizesFileReaderNamesFileLineAndValueOfEveryBadRow) {
  TempFolder tmp;
  const std::string file = tmp.file("sizes.csv");
  const std::string bad = " is not a positive finite diameter in metres";
  const struct {
    std::string csv, message;
  } rows[] = {
      {"# sieve\ndiameter\n0.001\n", file + ":2: the header of the sizes file must have a column `diameter_m`"},
      {"diameter_m\n0.001\nnan\n", file + ":3: `nan`" + bad},
      {"diameter_m\ninf\n", file + ":2: `inf`" + bad},
      {"diameter_m\n0\n", file + ":2: `0`" + bad},
      {"diameter_m\n0.001\n0.002\n-0.001\n", file + ":4: `-0.001`" + bad},
      {"diameter_m\nabout 1 mm\n", file + ":2: `about 1 mm`" + bad},
      {"diameter_m\n0.001m\n", file + ":2: `0.001m`" + bad},
      {"id,diameter_m\n1\n", file + ":2: row has no `diameter_m` value"},
      {"id,diameter_m\n1,\n", file + ":2: row has no `diameter_m` value"},
      {"", file + ": no diameters found (need a `diameter_m` header and rows)"},
      {"diameter_m\n\n# nothing\n", file + ": no diameters found (need a `diameter_m` header and rows)"},
  };
  for (const auto& r : rows) EXPECT_EQ(sizes_error(tmp, r.csv), r.message) << r.csv;
  try {
    read_sizes_csv(tmp.file("absent.csv"));
    ADD_FAILURE() << "a missing sizes file was read";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), tmp.file("absent.csv") + ": cannot open the sizes file");
  }
}

// ### [initial_state], [time], [output]

TEST(ErrorCatalogue, InitialStateTimeAndOutputValuesThatAreMissingOrOutOfRangeAreRefused) {
  TempFolder tmp;
  expect_rows(
      {
          {"[initial_state]\n",
           "case.toml:1: `initial_state.file`: missing: path of a final_state.csv written by an earlier run"},
          {grains_then("[initial_state]\nfile = \"x.csv\"\n"),
           "case.toml:4: `initial_state`: an initial state supplies every body: remove [[grains]], [[fixed_balls]], "
           "[fixed_layer] and [fixed_row]"},
          {"[initial_state]\nfile = \"runs/a/final_state.csv\"\n",
           "case.toml:2: `initial_state.file`: no state file " + tmp.file("runs/a/final_state.csv") +
               " (a relative path is relative to the case file's folder); run the case that writes it first"},
          {grains_then("[time]\nduration_s = -1.0\n"), "case.toml:5: `time.duration_s`: must be >= 0 (s)"},
          {grains_then("[time]\ndt_s = 0.0\n"),
           "case.toml:5: `time.dt_s`: must be positive (s); remove it to derive dt from the contact time"},
          {grains_then("[time]\ndt_s = -1e-6\n"),
           "case.toml:5: `time.dt_s`: must be positive (s); remove it to derive dt from the contact time"},
          {grains_then("[time]\nsteps_per_contact = 19\n"),
           "case.toml:5: `time.steps_per_contact`: must be at least 20 (SPEC: dt = t_c / N, N >= 20)"},
          {grains_then("[time]\nskin_fraction = 0\n"), "case.toml:5: `time.skin_fraction`: must be in (0, 1]"},
          {grains_then("[time]\nskin_fraction = 1.5\n"), "case.toml:5: `time.skin_fraction`: must be in (0, 1]"},
          {grains_then("[output]\ninterval_s = 0\n"), "case.toml:5: `output.interval_s`: must be positive (s)"},
          {grains_then("[output]\nsnapshot_interval_s = -1\n"),
           "case.toml:5: `output.snapshot_interval_s`: must be zero (no snapshots) or positive (s)"},
          {grains_then("[output]\ndirectory = \"\"\n"),
           "case.toml:5: `output.directory`: must not be empty: the folder the run writes (default runs/case)"},
      },
      tmp.path().string());
}

// ### [fluid], [fluid.free_stream], domain.bed_slope

TEST(ErrorCatalogue, FluidValuesOutOfRangeOrForTheWrongForcingAreRefusedNamingTheKey) {
  expect_rows({
      {"[fluid]\nslabs = 0\n", "case.toml:2: `fluid.slabs`: must be between 1 and 1000000"},
      {"[fluid]\nslabs = 1000001\n", "case.toml:2: `fluid.slabs`: must be between 1 and 1000000"},
      {"[fluid]\nslab_thickness_m = -0.001\n",
       "case.toml:2: `fluid.slab_thickness_m`: must be positive (m; the paper uses 0.001)"},
      {"[fluid]\nslab_thickness_m = 0\n",
       "case.toml:2: `fluid.slab_thickness_m`: must be positive (m; the paper uses 0.001)"},
      {"[fluid]\ndensity_kg_per_m3 = 0\n",
       "case.toml:2: `fluid.density_kg_per_m3`: must be positive (kg/m^3; water is 1000)"},
      {"[fluid]\nkinematic_viscosity_m2_per_s = 0\n",
       "case.toml:2: `fluid.kinematic_viscosity_m2_per_s`: must be positive (m^2/s; water is 1e-6)"},
      {"[fluid]\nvon_karman = 4.1\n", "case.toml:2: `fluid.von_karman`: must be in (0, 1) (0.41)"},
      {"[fluid]\npacked_concentration = 1.0\n", "case.toml:2: `fluid.packed_concentration`: must be in (0, 1) (0.6)"},
      {"[fluid]\npacked_concentration = 0\n", "case.toml:2: `fluid.packed_concentration`: must be in (0, 1) (0.6)"},
      {"[fluid]\nadded_mass_coefficient = -1\n",
       "case.toml:2: `fluid.added_mass_coefficient`: must be in [0, 10] (0.5 for a sphere)"},
      {"[fluid]\nconcentration_cap = 0.8\n",
       "case.toml:2: `fluid.concentration_cap`: must be in (0, 0.79): c* = (1 - c - c^2/3)^(-5/2) diverges at c = "
       "0.791"},
      {"[fluid]\nconcentration_cap = 0\n",
       "case.toml:2: `fluid.concentration_cap`: must be in (0, 0.79): c* = (1 - c - c^2/3)^(-5/2) diverges at c = "
       "0.791"},
      {"[fluid]\ntop = \"lid\"\n", "case.toml:2: `fluid.top`: \"lid\" is not one of \"stress_free\", \"free_stream\""},
      {"[fluid]\ntop = \"free_stream\"\n",
       "case.toml:2: `fluid.top`: \"free_stream\" needs a [fluid.free_stream] with a kind other than \"none\""},
      {"[fluid]\nconcentration_rule = \"cm\"\n",
       "case.toml:2: `fluid.concentration_rule`: \"cm\" is not one of \"centre_of_mass\", \"volume_slice\""},
      {"[fluid]\nvelocity_at_grain = \"centre\"\n",
       "case.toml:2: `fluid.velocity_at_grain`: \"centre\" is not one of \"cm_slab\", \"interpolated\""},
      {"[fluid]\n[fluid.free_stream]\nkind = \"wave\"\n",
       "case.toml:3: `fluid.free_stream.kind`: \"wave\" is not one of \"none\", \"sine\", \"half_sine_pulse\", "
       "\"series\", "
       "\"steady\""},
      {"[fluid]\n[fluid.free_stream]\nkind = \"sine\"\nperiod_s = 0\n",
       "case.toml:4: `fluid.free_stream.period_s`: must be positive (s)"},
      {"[fluid]\n[fluid.free_stream]\nkind = \"steady\"\namplitude_m_per_s = 1\n",
       "case.toml:4: `fluid.free_stream.amplitude_m_per_s`: it does not apply to kind = \"steady\""},
      {"[fluid]\n[fluid.free_stream]\nkind = \"half_sine_pulse\"\nphase_rad = 1\n",
       "case.toml:4: `fluid.free_stream.phase_rad`: it does not apply to kind = \"half_sine_pulse\""},
      {"[fluid]\n[fluid.free_stream]\nkind = \"sine\"\npressure_gradient_m_per_s2 = 0.1\n",
       "case.toml:4: `fluid.free_stream.pressure_gradient_m_per_s2`: it does not apply to kind = \"sine\""},
      {"[fluid]\n[fluid.free_stream]\nkind = \"sine\"\nfile = \"u.csv\"\n",
       "case.toml:4: `fluid.free_stream.file`: it does not apply to kind = \"sine\""},
      {"[domain]\nbed_slope = 1.5\n[fluid]\n",
       "case.toml:2: `domain.bed_slope`: must be tan(beta) in [-1, 1] (King's tunnel: -0.096 to 0.16)"},
      {"[domain]\nbed_slope = 0.1\ngravity_m_per_s2 = [0.5, 0, -9.8]\n[fluid]\n",
       "case.toml:2: `domain.bed_slope`: needs a vertical gravity_m_per_s2 (the slope turns it); give one or the "
       "other"},
  });
}

TEST(ErrorCatalogue, AFreeStreamSeriesFileThatIsMissingMalformedOrNotMonotoneIsRefused) {
  TempFolder tmp;
  const std::string base = tmp.path().string();
  const std::string series = "[fluid]\n[fluid.free_stream]\nkind = \"series\"\n";
  const std::string key = "case.toml:4: `fluid.free_stream.file`: ";
  EXPECT_EQ(
      case_error(series, base),
      "case.toml:2: `fluid.free_stream.file`: missing: a CSV with columns time_s and velocity_m_per_s (a relative "
      "path is relative to the case file)");
  EXPECT_EQ(case_error(series + "file = \"none.csv\"\n", base),
            key + tmp.file("none.csv") + ": cannot open the free-stream series");
  std::filesystem::create_directories(tmp.path() / "folder");
  EXPECT_EQ(case_error(series + "file = \"folder\"\n", base),
            key + tmp.file("folder") + ": cannot read the free-stream series: it is a folder");
  const std::string file = tmp.file("u.csv");
  const struct {
    std::string csv, message;
  } rows[] = {
      {"t,u\n0,0\n1,1\n", file + ":1: the header of the free-stream series must have a column `time_s`"},
      {"time_s,u\n0,0\n1,1\n", file + ":1: the header of the free-stream series must have a column `velocity_m_per_s`"},
      {"time_s,velocity_m_per_s\n0,0\n1,nan\n", file + ":3: `nan` is not a finite number (column `velocity_m_per_s`)"},
      {"time_s,velocity_m_per_s\n0,0\ninf,1\n", file + ":3: `inf` is not a finite number (column `time_s`)"},
      {"time_s,velocity_m_per_s\n0,0\n1\n", file + ":3: row has no `velocity_m_per_s` value"},
      {"time_s,velocity_m_per_s\n0,0\n", file + ": needs at least two rows (time_s, velocity_m_per_s)"},
      {"", file + ": needs at least two rows (time_s, velocity_m_per_s)"},
      {"time_s,velocity_m_per_s\n0,0\n1,1\n0.5,2\n",
       file + ": time_s must increase from row to row (data row 3, on line 4: 0.5 s after 1 s)"},
      {"time_s,velocity_m_per_s\n0,0\n# gap\n\n1,1\n1,2\n",
       file + ": time_s must increase from row to row (data row 3, on line 6: 1 s after 1 s)"},
  };
  for (const auto& r : rows) {
    write_text(file, r.csv);
    EXPECT_EQ(case_error(series + "file = \"u.csv\"\n", base), key + r.message) << r.csv;
  }
}

// ### [sheet_flow], [critical_angle]

TEST(ErrorCatalogue, SheetFlowValuesOutOfRangeAreRefusedNamingTheKey) {
  expect_rows({
      {"[fluid]\n[sheet_flow]\n",
       "case.toml:2: `sheet_flow`: needs a [fluid] whose [fluid.free_stream] kind is \"sine\" or \"half_sine_pulse\" "
       "(its period sets the cycles)"},
      {sheet_flow_then("periods = 2\ndiscarded_periods = 2\n"),
       "case.toml:6: `sheet_flow.discarded_periods`: must be >= 0 and leave at least one scored period (below "
       "periods)"},
      {sheet_flow_then("discarded_periods = -1\n"),
       "case.toml:5: `sheet_flow.discarded_periods`: must be >= 0 and leave at least one scored period (below "
       "periods)"},
      {sheet_flow_then("periods = 1\n"),
       "case.toml:5: `sheet_flow.periods`: must exceed discarded_periods (at least one period is scored)"},
      {sheet_flow_then("periods = 0\n"), "case.toml:5: `sheet_flow.periods`: must be between 1 and 100000"},
      {sheet_flow_then("sheet_concentration = 0.5\n"),
       "case.toml:5: `sheet_flow.sheet_concentration`: must be in (0, bed_concentration) (0.08: the sheet layer's "
       "upper "
       "edge)"},
      {sheet_flow_then("sheet_concentration = 0\n"),
       "case.toml:5: `sheet_flow.sheet_concentration`: must be in (0, bed_concentration) (0.08: the sheet layer's "
       "upper "
       "edge)"},
      {sheet_flow_then("bed_concentration = 1.0\n"),
       "case.toml:5: `sheet_flow.bed_concentration`: must be below 1 (0.3)"},
      {sheet_flow_then("settle_s = -1\n"), "case.toml:5: `sheet_flow.settle_s`: must be >= 0 (s)"},
      {sheet_flow_then("bin_m = 0\n"), "case.toml:5: `sheet_flow.bin_m`: must be positive (m)"},
      {sheet_flow_then("moving_fraction = 1\n"), "case.toml:5: `sheet_flow.moving_fraction`: must be in (0, 1)"},
      {sheet_flow_then("profile_phases = 1001\n"),
       "case.toml:5: `sheet_flow.profile_phases`: must be between 0 and 1000"},
  });
}

TEST(ErrorCatalogue, CriticalAngleValuesOutOfRangeAreRefusedNamingTheKey) {
  const auto angle = [](const std::string& more) { return grains_then("[critical_angle]\n" + more); };
  expect_rows({
      {angle("gamma2 = [0.5, 4.0]\n"), "case.toml:5: `critical_angle.gamma2`: every angle must be in [0, pi]"},
      {angle("gamma2 = []\n"), "case.toml:5: `critical_angle.gamma2`: must not be empty"},
      {angle("gamma2 = [true]\n"),
       "case.toml:5: `critical_angle.gamma2`: expected a list of angles (radians or strings like \"0.625pi\")"},
      {angle("r2_over_r1 = [0.5, 1.5]\n"), "case.toml:5: `critical_angle.r2_over_r1`: every ratio must be in (0, 1]"},
      {angle("repeats = 0\n"), "case.toml:5: `critical_angle.repeats`: must be between 1 and 10000"},
      {angle("settle_s = -1\n"), "case.toml:5: `critical_angle.settle_s`: must be >= 0 (s)"},
      {angle("step_deg = 0\n"), "case.toml:5: `critical_angle.step_deg`: must be in (0, 10] degrees"},
      {angle("hold_s = 0\n"), "case.toml:5: `critical_angle.hold_s`: must be positive (s)"},
      {angle("coarse_step_deg = 0.05\n"),
       "case.toml:5: `critical_angle.coarse_step_deg`: must be 0 (plain protocol) or larger than step_deg"},
      {angle("start_deg = 70\n"), "case.toml:5: `critical_angle.start_deg`: must be in [0, max_deg)"},
      {angle("max_deg = 90\n"), "case.toml:5: `critical_angle.max_deg`: must be in (0, 90) degrees"},
      {angle("failure_displacement = 0\n"),
       "case.toml:5: `critical_angle.failure_displacement`: must be positive (grain diameters)"},
      {angle("failure_displacement = 1.0\nslip_displacement = 1.5\n"),
       "case.toml:6: `critical_angle.slip_displacement`: must be in (0, failure_displacement] grain diameters (a "
       "stricter criterion than the run's)"},
      {angle("coarse_step_deg = 1.0\nslip_displacement = 0.05\n"),
       "case.toml:6: `critical_angle.slip_displacement`: applies only to the plain protocol (coarse_step_deg = 0): a "
       "bracketing run's holds depend on its criterion; remove it, set it to failure_displacement, or set "
       "coarse_step_deg = 0"},
      {angle("repose_step_deg = -1\n"),
       "case.toml:5: `critical_angle.repose_step_deg`: must be >= 0 degrees (0: no repose measurement)"},
      {angle("rest_speed = 0.2\n"),
       "case.toml:5: `critical_angle.rest_speed`: must be in [0, failure_displacement) grain diameters per second (0: "
       "never test for rest)"},
      {angle("rest_speed = 0\nend_hold_at_rest = true\n"),
       "case.toml:6: `critical_angle.end_hold_at_rest`: needs rest_speed > 0"},
      {angle("hold_s = 1\nmin_hold_s = 2\n"), "case.toml:6: `critical_angle.min_hold_s`: must be in [0, hold_s] (s)"},
      {grains_then("[[grains]]\ncount = 5\n[critical_angle]\n"),
       "case.toml:1: `grains`: the critical-angle experiment needs exactly one [[grains]] group (the swept shape "
       "replaces its shape)"},
  });
}

// ## State file

// A two-body state file: line 1 version, 2-3 box, 4 time, 5 columns, 6-7 bodies.
std::string two_body_state(const TempFolder& tmp) {
  World w;
  w.box.hi = {0.01, 0.01, 0.03};
  for (const double x : {0.002, 0.006}) {
    BodyInit init;
    init.position = {x, 0.005, 0.002};
    add_body(w, CompositeShape::sphere(0.0005), 2650.0, init);
  }
  write_state_file(tmp.file("good.csv"), w);
  return read_text(tmp.path() / "good.csv");
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "no `" << from << "` in\n" << text;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The state file `text` without its last body row's values after the second.
std::string last_row_cut_to_two_values(const std::string& text) {
  const auto last = text.rfind('\n', text.size() - 2) + 1;
  const auto second_comma = text.find(',', text.find(',', last) + 1);
  return text.substr(0, second_comma) + "\n";
}

TEST(ErrorCatalogue, ADamagedStateFileIsRefusedNamingFileLineAndValue) {
  TempFolder tmp;
  const std::string good = two_body_state(tmp);
  const std::string file = tmp.file("final_state.csv");
  const std::string columns =
      "r1_m,r2_m,gamma2_rad,density_kg_per_m3,frozen,x_m,y_m,z_m,qw,qx,qy,qz,vx_m_per_s,vy_m_per_s,vz_m_per_s,"
      "wx_rad_per_s,wy_rad_per_s,wz_rad_per_s,Lx_kg_m2_per_s,Ly_kg_m2_per_s,Lz_kg_m2_per_s";
  // The first body's r1_m, "0.00050000000000000001," at 17 digits.
  const auto body_row = good.find(columns) + columns.size() + 1;
  const std::string first_row = good.substr(body_row, good.find(',', body_row) + 1 - body_row);
  const std::string r1 = first_row.substr(0, first_row.size() - 1);
  ASSERT_EQ(std::stod(r1), 0.0005);
  const struct {
    std::string text, message;
  } rows[] = {
      {last_row_cut_to_two_values(good), file + ":7: expected 21 values, got 2"},
      {replaced(good, "\n" + first_row, "\n1," + first_row), file + ":6: expected 21 values, got 22"},
      {replaced(good, "\n" + first_row, "\nabc,"), file + ":6: `abc` is not a number"},
      {replaced(good, "\n" + first_row, "\n" + r1 + "x,"), file + ":6: `" + r1 + "x` is not a number"},
      {replaced(good, "\n" + first_row, "\nnan,"), file + ":6: non-finite value `nan`"},
      {replaced(good, "state v3", "state v9"),
       file + ":5: not a sheetflow state file of this version (first line must be `# sheetflow state v3`)"},
      {replaced(good, "qw,qx", "qx,qw"), file + ":5: unexpected columns; expected " + columns},
      {replaced(good, "# box_lo_m,", "# box_lo_m,1,"), file + ":2: box corner needs three numbers"},
      {replaced(good, "# time_s,", "# time_s,1,"), file + ":4: time needs one number"},
      {replaced(good, "# box_hi_m,", "# box_top,"),
       file + ": incomplete state file (missing version line, box or column header)"},
      {"", file + ": incomplete state file (missing version line, box or column header)"},
      {good.substr(0, good.find(columns) + columns.size() + 1), file + ":5: the state file holds no bodies"},
  };
  for (const auto& r : rows) {
    write_text(file, r.text);
    try {
      read_state_file(file);
      ADD_FAILURE() << "read:\n" << r.text;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), r.message) << r.text;
    }
  }
  try {
    read_state_file(tmp.file("absent.csv"));
    ADD_FAILURE() << "a missing state file was read";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), tmp.file("absent.csv") + ": cannot open the state file");
  }
}

}  // namespace
}  // namespace sheetflow
