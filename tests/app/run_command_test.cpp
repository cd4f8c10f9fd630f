// Runs the built `sheetflow run` on small fast cases: the run folder's files, determinism, restart from a
// final state, the different-case guard, and refusals that name the key on stderr.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "sheetflow_binary.hpp"
#include "sheetflow/app/default_case.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/state_file.hpp"
#include "sheetflow/io/time_series_writer.hpp"

namespace sheetflow {
namespace {

// `text` with the first occurrence of `from` replaced by `to` (the test fails if `from` is absent).
std::string replace_literal(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "no `" << from << "` in the case text";
  return at == std::string::npos ? text : text.substr(0, at) + to + text.substr(at + from.size());
}


namespace fs = std::filesystem;
using testing::read_text;
using testing::TempFolder;
using testing::write_text;

using testing::RunResult;
using testing::sheetflow_in;

// 12 spheres and 12 beach-sand composites dropping onto a rough base in a 6 x 6 mm periodic box.
std::string small_case(const std::string& directory, double duration_s, int seed = 3) {
  std::ostringstream c;
  c.precision(17);
  c << "title = \"small drop\"\nseed = " << seed << "\n"
    << "[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.01\n"
    << "[material]\nnormal_stiffness_N_per_m = 8000.0\nrestitution = 0.6\n"
    << "[fixed_layer]\nball_diameter_m = 0.001\n"
    << "[[grains]]\ncount = 12\nshape = \"sphere\"\ndiameter_m = 0.001\nz_min_m = 0.0012\nz_max_m = 0.005\n"
    << "[[grains]]\ncount = 12\nshape = \"composite\"\ndiameter_m = 0.001\nplacement = \"random\"\n"
    << "z_min_m = 0.0055\n"
    << "[time]\nduration_s = " << duration_s << "\n"
    << "[output]\ninterval_s = 0.005\ndirectory = \"" << directory << "\"\n";
  return c.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

// Values of summary.json read by Python's json module (which also checks that the file is valid JSON),
// one per key.
std::vector<std::string> json_values(const fs::path& file, const std::vector<std::string>& keys) {
  const fs::path out = file.parent_path() / ".json_values.txt";
  std::string command =
      "python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); print(\"\\n\".join(str(d[k]) for k in "
      "sys.argv[2:]))' '" +
      file.string() + "'";
  for (const auto& k : keys) command += " '" + k + "'";
  command += " >'" + out.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  const std::string text = read_text(out);
  fs::remove(out);
  if (status != 0) return {"<python3 failed: " + text + ">"};
  return lines_of(text);
}

TEST(RunCommand, RunFolderHoldsResolvedCaseTimeseriesFinalStateAndSummary) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", small_case("out", 0.02));
  const RunResult r = sheetflow_in(tmp.path(), "run -q case.toml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path out = tmp.path() / "out";
  for (const char* f : {"case.resolved.toml", "run.toml", "timeseries.csv", "final_state.csv", "summary.json",
                        "snapshots.h5", "snapshots.xdmf", "snapshots.xmf"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    ++files;
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "temporary file left: " << e.path();
  }
  EXPECT_EQ(files, 8u);
  EXPECT_NE(r.out.find("results: out/"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "") << "-q prints nothing on stderr";
}

TEST(RunCommand, ResolvedCaseReadsBackAsTheCaseThatRan) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", small_case("out", 0.01));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml").exit_code, 0);
  const CaseSpec ran = read_case_file((tmp.path() / "case.toml").string());
  const CaseSpec resolved = read_case_file((tmp.path() / "out" / "case.resolved.toml").string());
  EXPECT_EQ(write_case_toml(resolved), write_case_toml(ran));
  EXPECT_EQ(resolved.grains.size(), 2u);
  EXPECT_EQ(resolved.walls.size(), 1u) << "the default floor is written out";
  EXPECT_EQ(resolved.fixed_layer.spacing_m, 0.001) << "defaults are explicit";
}

TEST(RunCommand, TimeseriesHasTheWriterHeaderAndAFullRowPerOutput) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", small_case("out", 0.02));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml").exit_code, 0);
  const auto lines = lines_of(read_text(tmp.path() / "out" / "timeseries.csv"));
  ASSERT_GE(lines.size(), 5u) << "header, t = 0 and the outputs at 0.005, 0.01, 0.015, 0.02 s";
  EXPECT_EQ(lines[0], TimeSeriesWriter::header());
  const std::size_t columns = cells_of(lines[0]).size();
  double previous_time = -1.0;
  long previous_step = -1;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto cells = cells_of(lines[i]);
    ASSERT_EQ(cells.size(), columns) << "row " << i << ": " << lines[i];
    const double t = std::stod(cells[0]);
    const long step = std::stol(cells[1]);
    EXPECT_GT(t, previous_time);
    EXPECT_GT(step, previous_step);
    previous_time = t;
    previous_step = step;
  }
  EXPECT_EQ(std::stod(cells_of(lines[1])[0]), 0.0);
  EXPECT_NEAR(previous_time, 0.02, 1e-5) << "the last row is at the end of the run";
}

TEST(RunCommand, FinalStateHoldsEveryBodyAtTheEndTime) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", small_case("out", 0.02));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml").exit_code, 0);
  const StateFile s = read_state_file((tmp.path() / "out" / "final_state.csv").string());
  EXPECT_EQ(s.bodies.size(), 36u + 24u) << "6 x 6 fixed balls and 24 grains";
  std::size_t frozen = 0, composites = 0;
  for (const auto& b : s.bodies) {
    frozen += b.frozen;
    composites += b.gamma2_rad > 0.0;
  }
  EXPECT_EQ(frozen, 36u);
  EXPECT_EQ(composites, 12u);
  EXPECT_NEAR(s.time_s, 0.02, 1e-5);
  EXPECT_EQ(s.box.hi, (Vec3{0.006, 0.006, 0.01}));
}

TEST(RunCommand, SummaryJsonIsValidAndCountsTheBodies) {
  TempFolder tmp;
  std::string text = small_case("out", 0.01);
  text.replace(text.find("\"small drop\""), 12, "\"a \\\"quoted\\\" title \\\\ with a back-slash\"");
  write_text(tmp.path() / "case.toml", text);
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml").exit_code, 0);
  const auto v = json_values(tmp.path() / "out" / "summary.json",
                             {"title", "mobile_bodies", "fixed_bodies", "balls", "steps", "steps_per_contact"});
  ASSERT_EQ(v.size(), 6u) << (v.empty() ? "" : v[0]);
  EXPECT_EQ(v[0], "a \"quoted\" title \\ with a back-slash");
  EXPECT_EQ(v[1], "24");
  EXPECT_EQ(v[2], "36");
  EXPECT_EQ(v[3], "72");
  EXPECT_GT(std::stod(v[4]), 1000.0);
  EXPECT_NEAR(std::stod(v[5]), 20.0, 1e-6);
}

TEST(RunCommand, ResolvedCaseRunAgainGivesTheSameResultsBitForBit) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", small_case("out", 0.03));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml").exit_code, 0);
  const std::string state = read_text(tmp.path() / "out" / "final_state.csv");
  const std::string series = read_text(tmp.path() / "out" / "timeseries.csv");
  // Into the same folder (same case: allowed) and into another one.
  const RunResult again = sheetflow_in(tmp.path(), "run -q out/case.resolved.toml");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_text(tmp.path() / "out" / "final_state.csv"), state);
  EXPECT_EQ(read_text(tmp.path() / "out" / "timeseries.csv"), series);
  const RunResult elsewhere = sheetflow_in(tmp.path(), "run -q case.toml -o other");
  ASSERT_EQ(elsewhere.exit_code, 0) << elsewhere.err;
  EXPECT_EQ(read_text(tmp.path() / "other" / "final_state.csv"), state);
  EXPECT_EQ(read_text(tmp.path() / "other" / "timeseries.csv"), series);
}

TEST(RunCommand, AnotherSeedGivesAnotherResult) {
  TempFolder tmp;
  write_text(tmp.path() / "a.toml", small_case("a", 0.01, 3));
  write_text(tmp.path() / "b.toml", small_case("b", 0.01, 4));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q a.toml").exit_code, 0);
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q b.toml").exit_code, 0);
  EXPECT_NE(read_text(tmp.path() / "a" / "final_state.csv"), read_text(tmp.path() / "b" / "final_state.csv"));
}

// Case B: the bed of A's final state, for `duration_s`.
std::string restart_case(const std::string& state_file, const std::string& directory, double duration_s) {
  std::ostringstream c;
  c << "title = \"restart\"\n"
    << "[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.01\n"
    << "[material]\nnormal_stiffness_N_per_m = 8000.0\nrestitution = 0.6\n"
    << "[initial_state]\nfile = \"" << state_file << "\"\n"
    << "[time]\nduration_s = " << duration_s << "\n"
    << "[output]\ninterval_s = 0.005\ndirectory = \"" << directory << "\"\n";
  return c.str();
}

TEST(RunCommand, FinalStateUsedAsInitialStateWithZeroDurationReproducesItExactly) {
  TempFolder tmp;
  write_text(tmp.path() / "a.toml", small_case("a", 0.06));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q a.toml").exit_code, 0);
  write_text(tmp.path() / "b.toml", restart_case("a/final_state.csv", "b", 0.0));
  const RunResult b = sheetflow_in(tmp.path(), "run -q b.toml");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(read_text(tmp.path() / "b" / "final_state.csv"), read_text(tmp.path() / "a" / "final_state.csv"));
}

TEST(RunCommand, RestartedRunStartsFromTheSavedTimeEnergiesAndContacts) {
  TempFolder tmp;
  write_text(tmp.path() / "a.toml", small_case("a", 0.06));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q a.toml").exit_code, 0);
  write_text(tmp.path() / "b.toml", restart_case("a/final_state.csv", "b", 0.01));
  const RunResult b = sheetflow_in(tmp.path(), "run -q b.toml");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto a_rows = lines_of(read_text(tmp.path() / "a" / "timeseries.csv"));
  const auto b_rows = lines_of(read_text(tmp.path() / "b" / "timeseries.csv"));
  ASSERT_GE(b_rows.size(), 3u);
  const auto names = cells_of(a_rows[0]), a_last = cells_of(a_rows.back()), b_first = cells_of(b_rows[1]);
  ASSERT_EQ(a_last.size(), names.size());
  ASSERT_EQ(b_first.size(), names.size());
  // Time, energies, contacts, overlap, speed: all but the step and rebuild counters, which restart.
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] == "step" || names[k] == "neighbour_rebuilds") continue;
    EXPECT_EQ(b_first[k], a_last[k]) << "column " << names[k];
  }
  ASSERT_EQ(names[6], "contacts");
  EXPECT_GT(std::stoi(a_last[6]), 0) << "A ends as a bed with contacts";
  EXPECT_GT(std::stod(cells_of(b_rows.back())[0]), std::stod(a_last[0]) + 0.0099);
}

TEST(RunCommand, RerunIntoAFolderHoldingADifferentCaseIsRefusedUnlessOverwrite) {
  TempFolder tmp;
  write_text(tmp.path() / "a.toml", small_case("out", 0.01, 3));
  write_text(tmp.path() / "b.toml", small_case("out", 0.01, 4));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q a.toml").exit_code, 0);
  const std::string state = read_text(tmp.path() / "out" / "final_state.csv");
  const std::string resolved = read_text(tmp.path() / "out" / "case.resolved.toml");
  const RunResult refused = sheetflow_in(tmp.path(), "run -q b.toml");
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.err.find("already holds a run of a different case"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--overwrite"), std::string::npos) << refused.err;
  EXPECT_EQ(read_text(tmp.path() / "out" / "final_state.csv"), state) << "the earlier run is untouched";
  EXPECT_EQ(read_text(tmp.path() / "out" / "case.resolved.toml"), resolved);
  const RunResult replaced = sheetflow_in(tmp.path(), "run -q --overwrite b.toml");
  ASSERT_EQ(replaced.exit_code, 0) << replaced.err;
  EXPECT_NE(read_text(tmp.path() / "out" / "final_state.csv"), state);
  EXPECT_NE(read_text(tmp.path() / "out" / "case.resolved.toml").find("seed = 4"), std::string::npos);
}

TEST(RunCommand, AFolderWhoseResolvedCaseLacksAKeyAddedSinceWithItsDefaultHoldsTheSameCase) {
  TempFolder tmp;
  write_text(tmp.path() / "a.toml", small_case("out", 0.01, 3));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q a.toml").exit_code, 0);
  // An older version wrote no `bed_slope`; its default (0) is the value this case resolves to.
  const std::string resolved = read_text(tmp.path() / "out" / "case.resolved.toml");
  const std::string older = replace_literal(resolved, "bed_slope = 0.0\n", "");
  ASSERT_NE(older, resolved);
  write_text(tmp.path() / "out" / "case.resolved.toml", older);
  const RunResult rerun = sheetflow_in(tmp.path(), "run -q a.toml");
  EXPECT_EQ(rerun.exit_code, 0) << rerun.err;
  // With the key at another value it is another case.
  write_text(tmp.path() / "out" / "case.resolved.toml", replace_literal(resolved, "bed_slope = 0.0", "bed_slope = 0.1"));
  EXPECT_NE(sheetflow_in(tmp.path(), "run -q a.toml").exit_code, 0);
}

TEST(RunCommand, BadCasesExitNonZeroNamingTheKeyOnStderr) {
  TempFolder tmp;
  const std::string good = small_case("out", 0.01);
  const struct {
    const char* what;
    std::string text;
    std::string part;
  } cases[] = {
      {"misspelt key", replace_literal(good, "restitution = 0.6", "restitution = 0.6\nfrction = 0.3"),
       "did you mean `material.friction`?"},
      {"out of range", replace_literal(good, "restitution = 0.6", "restitution = 1.5"),
       "`material.restitution`"},
      {"too many grains",
       replace_literal(good, "count = 12\nshape = \"sphere\"", "count = 5000\nshape = \"sphere\""),
       "grains[0].count"},
      {"duplicate table", good + "[time]\n", "not valid TOML"},
      {"dt too large", replace_literal(good, "[time]\n", "[time]\ndt_s = 1e-4\n"),
       "time.dt_s = 0.0001 s exceeds t_c/10"},
  };
  for (const auto& c : cases) {
    write_text(tmp.path() / "bad.toml", c.text);
    const RunResult r = sheetflow_in(tmp.path(), "run -q bad.toml");
    EXPECT_NE(r.exit_code, 0) << c.what;
    EXPECT_NE(r.err.find("sheetflow: error: "), std::string::npos) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.part), std::string::npos) << c.what << ": " << r.err;
    EXPECT_FALSE(fs::exists(tmp.path() / "out")) << c.what << ": a refused case leaves no run folder";
  }
}

TEST(RunCommand, MissingCaseFileExitsNonZeroNamingIt) {
  TempFolder tmp;
  const RunResult r = sheetflow_in(tmp.path(), "run -q absent.toml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE((r.out + r.err).find("absent.toml"), std::string::npos) << r.out << r.err;
}

TEST(RunCommand, CaseRefusedWhileBuildingLeavesTheFolderFreeForTheCorrectedCase) {
  TempFolder tmp;
  const std::string good = small_case("out", 0.01);
  write_text(tmp.path() / "case.toml", replace_literal(good, "count = 12\nshape = \"sphere\"",
                                                          "count = 5000\nshape = \"sphere\""));
  EXPECT_NE(sheetflow_in(tmp.path(), "run -q case.toml").exit_code, 0);
  write_text(tmp.path() / "case.toml", good);
  const RunResult fixed = sheetflow_in(tmp.path(), "run -q case.toml");
  EXPECT_EQ(fixed.exit_code, 0) << fixed.err;
}

TEST(RunCommand, PrintDefaultPrintsTheBuiltInCaseWhichParses) {
  TempFolder tmp;
  const RunResult r = sheetflow_in(tmp.path(), "run --print-default");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, app::kDefaultCaseToml);
  const CaseSpec c = read_case_text(r.out, "<printed default>");
  EXPECT_EQ(c.grains.size(), 1u);
  EXPECT_EQ(c.grains[0].count, 300u);
  EXPECT_FALSE(fs::exists(tmp.path() / "runs")) << "printing runs nothing";
}

TEST(RunCommand, DefaultCaseShortenedRunsAndCountsItsBodies) {
  TempFolder tmp;
  std::string text = app::kDefaultCaseToml;
  const std::string from = "duration_s = 0.35", to = "duration_s = 0.002";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), to);
  write_text(tmp.path() / "default_short.toml", text);
  const RunResult r = sheetflow_in(tmp.path(), "run default_short.toml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto v = json_values(tmp.path() / "runs" / "default" / "summary.json", {"mobile_bodies", "fixed_bodies"});
  ASSERT_EQ(v.size(), 2u) << (v.empty() ? "" : v[0]);
  EXPECT_EQ(v[0], "300");
  EXPECT_EQ(v[1], "81") << "9 x 9 balls of 1.1 mm tile the 10 mm box";
  EXPECT_NE(r.err.find("dt = "), std::string::npos) << "the time step is printed at start-up: " << r.err;
  EXPECT_NE(r.err.find("t_c/20.0"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace sheetflow
