// The case files of examples/: each parses, each key carries a comment, and the restart example reads
// the final state that the settling example writes where its comments say.
#include <gtest/gtest.h>

#include <cctype>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "sheetflow_binary.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/sweep_cases.hpp"

namespace sheetflow {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::TempFolder;
using testing::write_text;

const fs::path examples_dir = fs::path(SHEETFLOW_SOURCE_DIR) / "examples";

std::vector<fs::path> example_cases() {
  std::vector<fs::path> cases;
  for (const auto& e : fs::recursive_directory_iterator(examples_dir))
    if (e.is_regular_file() && e.path().extension() == ".toml" && !e.path().string().ends_with(".sweep.toml"))
      cases.push_back(e.path());
  std::sort(cases.begin(), cases.end());
  return cases;
}

// The sweep files (README "Sweeps"): not case files, but a base case and the keys to vary.
std::vector<fs::path> example_sweeps() {
  std::vector<fs::path> sweeps;
  for (const auto& e : fs::recursive_directory_iterator(examples_dir))
    if (e.is_regular_file() && e.path().string().ends_with(".sweep.toml")) sweeps.push_back(e.path());
  std::sort(sweeps.begin(), sweeps.end());
  return sweeps;
}

int run_in(const fs::path& dir, const std::string& args, std::string* err = nullptr) {
  const testing::RunResult r = testing::sheetflow_in(dir, args);
  if (err) *err = r.err;
  return r.exit_code;
}

// `text` with the value of the first `duration_s = ...` replaced.
std::string with_duration(const std::string& text, const std::string& seconds) {
  const std::string key = "duration_s = ";
  const auto at = text.find(key);
  if (at == std::string::npos) {
    // No duration given (the default 0.1 s applies): set one in the [time] table, or add the table.
    const auto time = text.find("\n[time]\n");
    if (time == std::string::npos) return text + "\n[time]\nduration_s = " + seconds + "\n";
    return text.substr(0, time + 8) + "duration_s = " + seconds + "\n" + text.substr(time + 8);
  }
  const auto value = at + key.size();
  const auto end = text.find_first_not_of("0123456789.eE+-", value);
  return text.substr(0, value) + seconds + (end == std::string::npos ? "" : text.substr(end));
}

// A line that assigns a key: optional indent, a bare key, optional blanks, '='.
bool is_key_line(const std::string& line) {
  std::size_t i = line.find_first_not_of(" \t");
  const std::size_t start = i;
  while (i < line.size() && (std::isalnum(static_cast<unsigned char>(line[i])) || line[i] == '_')) ++i;
  if (i == start || start == std::string::npos) return false;
  i = line.find_first_not_of(" \t", i);
  return i != std::string::npos && line[i] == '=';
}

TEST(Examples, TheThreeDocumentedExamplesExist) {
  for (const char* name :
       {"dry/sphere_bed_settling.toml", "dry/mixed_shapes_polydisperse.toml", "dry/restart_from_settled.toml"})
    EXPECT_TRUE(fs::is_regular_file(examples_dir / name)) << name;
}

TEST(Examples, EveryExampleCaseParsesOrOnlyLacksItsInitialState) {
  const auto cases = example_cases();
  ASSERT_GE(cases.size(), 3u);
  for (const fs::path& p : cases) {
    try {
      const CaseSpec c = read_case_file(p.string());
      EXPECT_FALSE(c.grains.empty() && c.initial_state_file.empty() && !c.fluid) << p;  // a fluid may run alone
    } catch (const CaseError& e) {
      // Only a state file that no run has written yet is allowed to be missing.
      const std::string m = e.what();
      EXPECT_NE(m.find("`initial_state.file`"), std::string::npos) << p << ": " << m;
      EXPECT_NE(m.find("no state file"), std::string::npos) << p << ": " << m;
      EXPECT_NE(m.find("final_state.csv"), std::string::npos) << p << ": " << m;
    }
  }
}

TEST(Examples, EveryKeyOfEveryExampleHasAComment) {
  std::vector<fs::path> files = example_cases();
  for (const fs::path& p : example_sweeps()) files.push_back(p);
  for (const fs::path& p : files) {
    std::istringstream in(read_text(p));
    std::string line, previous;
    for (int n = 1; std::getline(in, line); ++n) {
      if (is_key_line(line)) {
        const bool commented = line.find('#') != std::string::npos || previous.rfind("#", 0) == 0;
        EXPECT_TRUE(commented) << p.filename() << ":" << n << ": " << line;
      }
      previous = line;
    }
  }
}

TEST(Examples, RestartExampleStartsFromTheSettlingExamplesFinalState) {
  // The examples' layout in a scratch checkout: examples/dry/ and runs/ side by side, run from its root.
  TempFolder tmp;
  fs::create_directories(tmp.path() / "examples" / "dry");
  const fs::path settle = tmp.path() / "examples" / "dry" / "sphere_bed_settling.toml";
  const fs::path restart = tmp.path() / "examples" / "dry" / "restart_from_settled.toml";
  write_text(settle, with_duration(read_text(examples_dir / "dry" / "sphere_bed_settling.toml"), "0.005"));
  write_text(restart, with_duration(read_text(examples_dir / "dry" / "restart_from_settled.toml"), "0.002"));
  try {
    read_case_file(restart.string());
    FAIL() << "the restart example parsed before its state file was written";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("runs/sphere_bed_settling/final_state.csv"), std::string::npos) << e.what();
  }
  std::string err;
  ASSERT_EQ(run_in(tmp.path(), "run -q examples/dry/sphere_bed_settling.toml", &err), 0) << err;
  const CaseSpec c = read_case_file(restart.string());
  EXPECT_EQ(fs::path(c.initial_state_file), tmp.path() / "runs" / "sphere_bed_settling" / "final_state.csv");
  ASSERT_EQ(run_in(tmp.path(), "run -q examples/dry/restart_from_settled.toml", &err), 0) << err;
  EXPECT_TRUE(fs::is_regular_file(tmp.path() / "runs" / "restart_from_settled" / "final_state.csv"));
}

TEST(Examples, EveryExampleRunsBriefly) {
  TempFolder tmp;
  for (const fs::path& p : example_cases()) {
    const std::string text = read_text(p);
    if (text.find("[initial_state]") != std::string::npos) continue;  // run by the test above
    const fs::path copy = tmp.path() / p.filename();
    write_text(copy, with_duration(text, "0.001"));
    std::string err;
    EXPECT_EQ(run_in(tmp.path(), "run -q '" + copy.filename().string() + "'", &err), 0) << p << ": " << err;
  }
}

TEST(Examples, TheFigureSweepsExpandIntoThePapersCases) {
  // figures 3 (R2/R1 = 1/2 and 2/3) and 4, the 2/3 series, the sensitivity, the setup details and the friction
  // calibration (each by both protocols), the protocol comparison, two slab-resolution sweeps, Slurm's tiny one
  ASSERT_EQ(example_sweeps().size(), 14u);
  // Figure 3: 9 shapes x 10 seeds, each case one repeat of the shape and seed the critical-angle command runs.
  const SweepPlan f3 = expand_sweep(read_sweep_file((examples_dir / "figure3.sweep.toml").string()));
  ASSERT_EQ(f3.cases.size(), 90u);
  EXPECT_EQ(f3.cases.front().name, "gamma0pi_seed1");
  EXPECT_EQ(f3.cases.back().name, "gamma1pi_seed10");
  EXPECT_EQ(f3.cases[1].name, "gamma0.125pi_seed1") << "every shape's first seed runs before any second seed";
  const CaseSpec whole = read_case_file((examples_dir / "critical_angle" / "figure3.toml").string());
  for (std::size_t i = 0; i < f3.cases.size(); ++i) {
    const CaseSpec c = read_case_text(f3.cases[i].case_toml, f3.cases[i].name);
    ASSERT_TRUE(c.critical_angle.has_value());
    EXPECT_EQ(c.critical_angle->repeats, 1u);
    ASSERT_EQ(c.critical_angle->gamma2_rad.size(), 1u);
    EXPECT_EQ(c.critical_angle->gamma2_rad[0], whole.critical_angle->gamma2_rad[i % 9]) << f3.cases[i].name;
    EXPECT_EQ(c.seed, whole.seed + i / 9) << f3.cases[i].name;
  }
  // Figure 4: the 12 King cases of examples/king1991/, but for their titles and folders.
  const SweepPlan f4 = expand_sweep(read_sweep_file((examples_dir / "figure4.sweep.toml").string()));
  ASSERT_EQ(f4.cases.size(), 12u);
  const std::vector<std::string> slopes{"m0.096", "m0.05", "0", "0.05", "0.10", "0.16"};
  for (std::size_t i = 0; i < f4.cases.size(); ++i) {
    CaseSpec king = read_case_file(
        (examples_dir / "king1991" / ((i < 6 ? "spheres" : "composites") + std::string("_slope") + slopes[i % 6] + ".toml"))
            .string());
    CaseSpec c = read_case_text(f4.cases[i].case_toml, f4.cases[i].name);
    EXPECT_EQ(c.title, "King (1991) sheet flow [" + f4.cases[i].name + "]");
    c.title = king.title;
    c.output.directory = king.output.directory;
    EXPECT_EQ(write_case_toml(c), write_case_toml(king)) << f4.cases[i].name;
  }
}

// One shipped sweep, expanded, and figure 3's case that the critical-angle sweeps start from.
SweepPlan example_sweep(const char* file) { return expand_sweep(read_sweep_file((examples_dir / file).string())); }
CaseSpec figure3_case() { return read_case_file((examples_dir / "critical_angle" / "figure3.toml").string()); }

// The cases of a shipped sweep file with their names, each read as the sweep reads it; expects their number.
std::vector<std::pair<std::string, CaseSpec>> sweep_cases(const char* file, std::size_t expected) {
  std::vector<std::pair<std::string, CaseSpec>> cases;
  for (const SweepCase& k : example_sweep(file).cases) cases.emplace_back(k.name, read_case_text(k.case_toml, k.name));
  EXPECT_EQ(cases.size(), expected) << file;
  return cases;
}

TEST(Examples, TheSensitivitySweepChangesOneSettingAtATimeFromTheFigure3Case) {
  const CaseSpec base = figure3_case();
  // Figure 3 fails a hold at 1 d_n and reports the 0.1 d_n slip angle beside it: both criteria in every case.
  EXPECT_EQ(base.critical_angle->failure_displacement, 1.0);
  EXPECT_EQ(base.critical_angle->slip_displacement, 0.1);
  for (const auto& [name, c] : sweep_cases("critical_angle_sensitivity.sweep.toml", 40u)) {
    ASSERT_EQ(c.critical_angle->gamma2_rad.size(), 1u);
    const bool sphere = c.critical_angle->gamma2_rad[0] == 0.0;
    // How many settings differ from figure 3's: hold time, failure criterion, hidden caps, rolling resistance.
    const int changed = (c.critical_angle->hold_s != base.critical_angle->hold_s) +
                        (c.critical_angle->failure_displacement != base.critical_angle->failure_displacement) +
                        (c.critical_angle->slip_displacement != base.critical_angle->slip_displacement) +
                        (c.contact.hidden_cap_filter != base.contact.hidden_cap_filter) +
                        (c.material.contact.rolling_friction != base.material.contact.rolling_friction);
    EXPECT_EQ(changed, 1) << name << ": the references are the figure-3 sweep's cases";
    EXPECT_EQ(sphere, name.rfind("rolling", 0) == 0) << name;
  }
}

TEST(Examples, TheSetupSweepChangesThePlacementTheBaseTheDepthTheFootprintOrTheDropHeightOfTheFigure3Bed) {
  const CaseSpec base = figure3_case();
  ASSERT_EQ(base.grains[0].placement, Placement::random);
  for (const auto& [name, c] : sweep_cases("critical_angle_setup.sweep.toml", 50u)) {
    const bool rough = c.fixed_layer.ball_diameter_m > 0.0, row = c.fixed_row.ball_diameter_m > 0.0;
    const bool deep = c.grains[0].count == 2 * base.grains[0].count && c.domain.length_x_m == base.domain.length_x_m;
    const bool wide = c.grains[0].count == 2 * base.grains[0].count && c.domain.length_x_m == 2 * base.domain.length_x_m;
    const bool lattice = c.grains[0].placement == Placement::lattice;
    const bool tall = c.grains[0].count == base.grains[0].count && c.domain.height_m == 2 * base.domain.height_m;
    EXPECT_NE(rough, row) << "a fixed row or a fixed layer, not both: " << name;
    EXPECT_EQ(rough + deep + wide + lattice + tall, 1) << name << ": the references are the figure-3 sweep's cases";
    EXPECT_EQ(lattice, name.find("lattice") != std::string::npos) << name;
    // The deep and the tall bed are placed in a region twice as high, the others in the figure-3 bed's.
    EXPECT_EQ(c.domain.height_m, (deep || tall ? 2.0 : 1.0) * base.domain.height_m) << name;
    EXPECT_EQ(tall, name.find("tall") != std::string::npos) << name;
    EXPECT_EQ(c.grains[0].z_max_m.value_or(-1.0), c.domain.height_m) << name;
    EXPECT_EQ(c.critical_angle->hold_s, base.critical_angle->hold_s) << name;
    EXPECT_EQ(c.material.contact.friction, base.material.contact.friction) << name;
  }
}

// The one setting a sensitivity or setup case changes, put back to the reference's (`f`).
void put_back_sensitivity(CaseSpec& c, const CaseSpec& f) {
  c.critical_angle->hold_s = f.critical_angle->hold_s;
  c.critical_angle->min_hold_s = f.critical_angle->min_hold_s;
  c.contact.hidden_cap_filter = f.contact.hidden_cap_filter;
  c.material.contact.rolling_friction = f.material.contact.rolling_friction;
}
void put_back_setup(CaseSpec& c, const CaseSpec& f) {
  c.grains[0].placement = f.grains[0].placement;
  c.grains[0].count = f.grains[0].count;
  c.domain.length_x_m = f.domain.length_x_m;
  c.domain.height_m = f.domain.height_m;
  c.grains[0].z_max_m = f.grains[0].z_max_m;
}
// The tilt protocol of `like` (plain or bracket-and-refine) given to `c`.
void take_protocol(CaseSpec& c, const CaseSpec& like) {
  c.critical_angle->coarse_step_deg = like.critical_angle->coarse_step_deg;
  c.critical_angle->repose_step_deg = like.critical_angle->repose_step_deg;
  c.critical_angle->slip_displacement = like.critical_angle->slip_displacement;
}
// `c` is `f` but for its title and output folder.
void expect_same_case(CaseSpec c, const CaseSpec& f, const std::string& what) {
  c.title = f.title;
  c.output.directory = f.output.directory;
  EXPECT_EQ(write_case_toml(c), write_case_toml(f)) << what;
}

// The two sweeps measure each setting against the figure-3 bed of the same shape and seed, which the figure-3
// sweep runs: with its one setting put back, every case is a figure-3 sweep case but for its title and folder.
TEST(Examples, TheSetupAndSensitivitySweepsCompareWithTheFigure3SweepsCases) {
  const CaseSpec base = figure3_case();
  const SweepPlan f3 = example_sweep("figure3.sweep.toml");
  const auto figure3_twin = [&](const CaseSpec& c) -> const SweepCase* {
    for (const SweepCase& k : f3.cases) {
      const CaseSpec f = read_case_text(k.case_toml, k.name);
      if (f.seed == c.seed && f.critical_angle->gamma2_rad == c.critical_angle->gamma2_rad) return &k;
    }
    return nullptr;
  };
  const auto expect_twin = [&](CaseSpec c, const std::string& name) {
    const SweepCase* twin = figure3_twin(c);
    ASSERT_NE(twin, nullptr) << name << ": no figure-3 case of its shape and seed";
    expect_same_case(c, read_case_text(twin->case_toml, twin->name), name + " against " + twin->name);
  };
  std::size_t compared = 0;
  for (auto [name, c] : sweep_cases("critical_angle_sensitivity.sweep.toml", 40u)) {
    put_back_sensitivity(c, base);
    expect_twin(c, name);
    ++compared;
  }
  for (auto [name, c] : sweep_cases("critical_angle_setup.sweep.toml", 50u)) {
    if (c.fixed_layer.ball_diameter_m > 0.0) continue;  // another base case: the rough floor
    put_back_setup(c, base);
    expect_twin(c, name);
    ++compared;
  }
  EXPECT_EQ(compared, 80u);
}

TEST(Examples, TheProtocolSweepIsTheFigure3SweepsCasesWithTheBracketInsteadOfThePlainClimb) {
  const SweepPlan f3 = example_sweep("figure3.sweep.toml");
  std::size_t compared = 0;
  for (auto [name, c] : sweep_cases("critical_angle_protocol.sweep.toml", 15u)) {
    EXPECT_EQ(c.critical_angle->coarse_step_deg, 1.0) << name;
    EXPECT_EQ(c.critical_angle->repose_step_deg, 0.0) << name;
    const auto twin =
        std::find_if(f3.cases.begin(), f3.cases.end(), [&](const SweepCase& k) { return k.name == name; });
    ASSERT_NE(twin, f3.cases.end()) << name << ": the plain reference has the same name in the figure-3 sweep";
    const CaseSpec f = read_case_text(twin->case_toml, twin->name);
    EXPECT_EQ(f.critical_angle->coarse_step_deg, 0.0) << twin->name;
    take_protocol(c, f);
    expect_same_case(c, f, name + " against the figure-3 sweep's " + twin->name);
    ++compared;
  }
  EXPECT_EQ(compared, 15u);
}

// The bracketed sweep's case `b` is the plain sweep's case `p` of the same place, given the protocol of `like`.
void expect_plain_case_with_protocol(const std::pair<std::string, CaseSpec>& b, std::pair<std::string, CaseSpec> p,
                                     const CaseSpec& like, const std::string& what) {
  EXPECT_EQ(b.first, p.first) << what << ": the plain sweep's cases in the same order";
  take_protocol(p.second, like);
  expect_same_case(p.second, b.second, b.first + ": the plain sweep's case with the bracket");
}

// The fast protocol's sensitivities, setup details and friction scan: each case is the protocol sweep's case of
// its shape and seed (the bracketed reference) with its one setting changed, as the plain sweep's same-named case
// is the figure-3 sweep's.
void expect_bracketed_twins(const char* bracketed_file, const char* plain_file, std::size_t expected,
                            const std::function<void(CaseSpec&, const CaseSpec&)>& put_back) {
  const auto plain = sweep_cases(plain_file, expected);
  const auto references = sweep_cases("critical_angle_protocol.sweep.toml", 15u);
  const auto bracketed = sweep_cases(bracketed_file, expected);
  ASSERT_EQ(bracketed.size(), plain.size());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < bracketed.size(); ++i) {
    auto [name, c] = bracketed[i];
    EXPECT_EQ(c.critical_angle->coarse_step_deg, 1.0) << name;
    EXPECT_EQ(c.critical_angle->repose_step_deg, 0.0) << name;
    expect_plain_case_with_protocol(bracketed[i], plain[i], c, bracketed_file);
    if (c.fixed_layer.ball_diameter_m > 0.0) continue;  // another base case: the rough floor
    const auto twin = std::find_if(references.begin(), references.end(), [&](const auto& r) {
      return r.second.seed == c.seed && r.second.critical_angle->gamma2_rad == c.critical_angle->gamma2_rad;
    });
    ASSERT_NE(twin, references.end()) << name << ": no protocol-sweep case of its shape and seed";
    put_back(c, twin->second);
    expect_same_case(c, twin->second, name + " against the protocol sweep's " + twin->first);
    ++compared;
  }
  EXPECT_GT(compared, 0u) << bracketed_file;
}

TEST(Examples, TheBracketedSensitivitySweepComparesWithTheProtocolSweepsCases) {
  expect_bracketed_twins("critical_angle_sensitivity_bracket.sweep.toml", "critical_angle_sensitivity.sweep.toml", 40u,
                         put_back_sensitivity);
}

TEST(Examples, TheBracketedSetupAndFrictionSweepsCompareWithTheProtocolSweepsCases) {
  expect_bracketed_twins("critical_angle_setup_bracket.sweep.toml", "critical_angle_setup.sweep.toml", 50u,
                         put_back_setup);
  expect_bracketed_twins("sphere_friction_bracket.sweep.toml", "sphere_friction.sweep.toml", 20u,
                         [](CaseSpec& c, const CaseSpec& f) {
                           EXPECT_NE(c.material.contact.friction, f.material.contact.friction)
                               << "mu = 0.5 is the reference";
                           c.material.contact.friction = f.material.contact.friction;
                         });
}

TEST(Examples, TheTwoThirdsSeriesIsFigure3sBedWithTheLargerSecondBall) {
  const CaseSpec base = figure3_case();
  for (const auto& [name, c] : sweep_cases("figure3_ratio2_3.sweep.toml", 25u)) {
    ASSERT_EQ(c.critical_angle->r2_over_r1.size(), 1u) << name;
    EXPECT_NEAR(c.critical_angle->r2_over_r1[0], 2.0 / 3.0, 1e-15) << name;
    ASSERT_EQ(c.critical_angle->gamma2_rad.size(), 1u) << name;
    EXPECT_GT(c.critical_angle->gamma2_rad[0], 0.0) << "composites only: " << name;
    EXPECT_EQ(c.critical_angle->hold_s, base.critical_angle->hold_s) << name;
    EXPECT_EQ(c.critical_angle->step_deg, base.critical_angle->step_deg) << name;
  }
}

// Its angles compare with the protocol sweep's R2/R1 = 1/2 cases, measured the same way.
TEST(Examples, TheBracketedTwoThirdsSeriesIsThePlainSeriesWithTheBracket) {
  const auto plain = sweep_cases("figure3_ratio2_3.sweep.toml", 25u);
  const auto bracketed = sweep_cases("figure3_ratio2_3_bracket.sweep.toml", 25u);
  const CaseSpec reference = sweep_cases("critical_angle_protocol.sweep.toml", 15u).front().second;
  ASSERT_EQ(bracketed.size(), plain.size());
  for (std::size_t i = 0; i < bracketed.size(); ++i)  // with the protocol sweep's bracket
    expect_plain_case_with_protocol(bracketed[i], plain[i], reference, "figure3_ratio2_3_bracket.sweep.toml");
}

TEST(Examples, TheFrictionCalibrationVariesOnlyTheSpheresFriction) {
  const CaseSpec base = figure3_case();
  EXPECT_EQ(base.material.contact.friction, 0.5) << "mu = 0.5 comes from the figure-3 sweep";
  std::vector<double> mus;
  for (const auto& [name, c] : sweep_cases("sphere_friction.sweep.toml", 20u)) {
    ASSERT_EQ(c.critical_angle->gamma2_rad.size(), 1u) << name;
    EXPECT_EQ(c.critical_angle->gamma2_rad[0], 0.0) << "spheres only: " << name;
    EXPECT_EQ(c.material.contact.rolling_friction, 0.0) << name;
    EXPECT_EQ(c.critical_angle->failure_displacement, base.critical_angle->failure_displacement) << name;
    mus.push_back(c.material.contact.friction);
  }
  for (const double mu : {0.2, 0.3, 0.7, 1.0})
    EXPECT_EQ(std::count(mus.begin(), mus.end(), mu), 5) << "mu = " << mu;
}

TEST(Examples, TheSlabResolutionSweepsKeepTheColumnAndChangeOnlyItsSlabs) {
  for (const char* name : {"slab_resolution.sweep.toml", "slab_resolution_quick.sweep.toml"}) {
    const SweepPlan s = example_sweep(name);
    ASSERT_GE(s.cases.size(), 2u) << name;
    std::vector<int> slabs;
    for (const SweepCase& k : s.cases) {
      const CaseSpec c = read_case_text(k.case_toml, k.name);
      ASSERT_TRUE(c.fluid.has_value()) << k.name;
      EXPECT_NEAR(static_cast<double>(c.fluid->column.slabs) * c.fluid->column.slab_thickness_m, 0.04, 1e-12) << k.name;
      slabs.push_back(static_cast<int>(c.fluid->column.slabs));
    }
    EXPECT_NE(std::find(slabs.begin(), slabs.end(), 40), slabs.end()) << name;
    EXPECT_NE(std::find(slabs.begin(), slabs.end(), 80), slabs.end()) << name;
  }
}

}  // namespace
}  // namespace sheetflow
