// `sheetflow run` of cases with a fluid: the fluid alone follows its free stream, and grains in water write
// the fluid outputs beside the usual ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "sheetflow_binary.hpp"

namespace sheetflow {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::RunResult;
using testing::sheetflow_in;
using testing::TempFolder;
using testing::write_text;

// The cells of each row after the header, as text.
std::vector<std::vector<std::string>> text_rows_of(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

// The same, each cell a number.
std::vector<std::vector<double>> rows_of(const std::string& text) {
  std::vector<std::vector<double>> rows;
  for (const auto& cells : text_rows_of(text)) {
    std::vector<double> row;
    for (const auto& cell : cells) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(FluidRun, TheFluidAloneRunsFromACaseAndItsUpperSlabsFollowTheFreeStream) {
  TempFolder tmp;
  // Laminar 2 cm column, Stokes layer of 1.2 mm: far from the wall the fluid moves with U∞.
  write_text(tmp.path() / "case.toml",
             "[fluid]\nslabs = 40\nslab_thickness_m = 0.0005\nmixing_length = false\n"
             "[fluid.free_stream]\nkind = \"sine\"\namplitude_m_per_s = 0.5\nperiod_s = 1.0\n"
             "[time]\nduration_s = 1.0\ndt_s = 0.001\n[output]\ninterval_s = 0.05\ndirectory = \"out\"\n");
  const RunResult r = sheetflow_in(tmp.path(), "run -q case.toml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path out = tmp.path() / "out";
  for (const char* f : {"fluid_profiles.csv", "fluid_series.csv", "timeseries.csv", "summary.json"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().extension(), ".partial") << "left unfinished: " << e.path();
  const auto series = rows_of(read_text(out / "fluid_series.csv"));
  ASSERT_EQ(series.size(), 21u);  // t = 0, 0.05, ..., 1
  for (const auto& row : series) EXPECT_NEAR(row[2], row[1], 0.01 * 0.5) << "t = " << row[0];
  const auto profiles = rows_of(read_text(out / "fluid_profiles.csv"));
  EXPECT_EQ(profiles.size(), 21u * 40u);
  EXPECT_NE(read_text(out / "summary.json").find("\"contact_duration_s\": null"), std::string::npos);
}

TEST(FluidRun, GrainsInWaterWriteTheFluidProfilesWithTheirConcentration) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml",
             "[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.02\n"
             "[fixed_layer]\nball_diameter_m = 0.001\n"
             "[[grains]]\ncount = 20\ndiameter_m = 0.001\nz_min_m = 0.0012\nz_max_m = 0.012\n"
             "[fluid]\nslabs = 20\n[fluid.free_stream]\nkind = \"sine\"\namplitude_m_per_s = 0.3\nperiod_s = 2.0\n"
             "[time]\nduration_s = 0.02\n[output]\ninterval_s = 0.01\ndirectory = \"out\"\n");
  const RunResult r = sheetflow_in(tmp.path(), "run -q case.toml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto profiles = rows_of(read_text(tmp.path() / "out" / "fluid_profiles.csv"));
  ASSERT_EQ(profiles.size(), 3u * 20u);
  double solids = 0.0;
  for (std::size_t k = 0; k < 20; ++k) solids += profiles[k][5] * 0.006 * 0.006 * 0.001;  // uncapped c
  // 20 grains and the 36 fixed balls of 1 mm: their volume is in the column.
  EXPECT_NEAR(solids, 56 * 3.14159265358979 / 6.0 * 1e-9, 1e-12);
}

// 40 spheres under a short wave: seconds, not physics (the physics is in tests/protocols/sheet_flow_test.cpp).
std::string tiny_sheet_flow(double slope, const std::string& dir) {
  return "[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.02\nbed_slope = " + std::to_string(slope) +
         "\n[fixed_layer]\nball_diameter_m = 0.001\n"
         "[[grains]]\ncount = 40\nshape = \"sphere\"\ndiameter_m = 0.001\nplacement = \"random\"\nz_min_m = 0.0012\n"
         "z_max_m = 0.008\n[fluid]\nslabs = 20\n[fluid.free_stream]\nkind = \"sine\"\namplitude_m_per_s = 0.8\n"
         "period_s = 0.1\n[sheet_flow]\nsettle_s = 0.02\nperiods = 2\ndiscarded_periods = 1\nprofile_phases = 4\n"
         "[output]\ninterval_s = 0.005\ndirectory = \"" + dir + "\"\n";
}

TEST(SheetFlowCommand, WritesFluxCyclesProfilesAndASummaryThatTheReportTurnsIntoFigures) {
  TempFolder tmp;
  write_text(tmp.path() / "flat.toml", tiny_sheet_flow(0.0, "flat"));
  write_text(tmp.path() / "steep.toml", tiny_sheet_flow(0.1, "steep"));
  for (const char* c : {"flat.toml", "steep.toml"}) {
    const RunResult r = sheetflow_in(tmp.path(), std::string("sheet-flow -q --no-plot ") + c);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const fs::path out = tmp.path() / "flat";
  for (const char* f : {"flux.csv", "cycles.csv", "profiles.csv", "summary.json", "final_state.csv", "case.resolved.toml"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  const std::string cycles = read_text(out / "cycles.csv");
  EXPECT_NE(cycles.find("1,first_half,1,"), std::string::npos) << cycles;
  EXPECT_NE(cycles.find("0,first_half,0,"), std::string::npos) << "period 0 is discarded: " << cycles;
  EXPECT_EQ(rows_of(read_text(out / "profiles.csv")).size(), 4u * 20u);  // 4 phases of the one scored period
  const RunResult rep = sheetflow_in(tmp.path(), "report -o report flat steep");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  for (const char* f : {"figure4.png", "figure4.csv", "figure5.png", "figure5.csv", "empirical.csv", "runs.csv"})
    EXPECT_TRUE(fs::is_regular_file(tmp.path() / "report" / f)) << f;
  // runs.csv: a row per run, sorted by slope; the flat run's numbers against its own files.
  const auto runs = text_rows_of(read_text(tmp.path() / "report" / "runs.csv"));
  ASSERT_EQ(runs.size(), 2u);
  ASSERT_EQ(runs[0].size(), 26u);
  EXPECT_EQ(std::stod(runs[0][1]), 0.0);
  EXPECT_EQ(std::stod(runs[1][1]), 0.1);
  EXPECT_EQ(runs[0][3], "1") << "one scored period";
  const std::string summary = read_text(out / "summary.json");
  const std::size_t first_half = summary.find("\"mean_transport_m2\": ", summary.find("\"first_half\""));
  ASSERT_NE(first_half, std::string::npos) << summary;
  EXPECT_EQ(std::stod(runs[0][4]), std::stod(summary.substr(first_half + 21)));
  // Top slab, sheet layer and bed surface over the scored period (phase 1 to 2) of flux.csv.
  double top_max = -1e300, top_min = 1e300, sheet_max = 0.0;
  for (const auto& row : rows_of(read_text(out / "flux.csv"))) {
    if (row[1] < 1.0 || row[1] >= 2.0) continue;
    top_max = std::max(top_max, row[8]);
    top_min = std::min(top_min, row[8]);
    sheet_max = std::max(sheet_max, row[7]);
  }
  EXPECT_NEAR(std::stod(runs[0][16]), top_max, 1e-9 * std::abs(top_max));
  EXPECT_NEAR(std::stod(runs[0][17]), top_min, 1e-9 * std::abs(top_min));
  EXPECT_NEAR(std::stod(runs[0][18]), top_max / 0.8, 1e-9);  // U = 0.8 m/s
  EXPECT_NEAR(std::stod(runs[0][20]), sheet_max, 1e-12);
  EXPECT_GT(top_max, 0.0);
  EXPECT_LT(top_min, 0.0) << "the top slab follows the wave both ways";
  // Three formula rows (Ribberink with two roughnesses, Nielsen), each with the flat run's ratio to it.
  const auto formulas = text_rows_of(read_text(tmp.path() / "report" / "empirical.csv"));
  for (const auto& cells : formulas) {
    ASSERT_EQ(cells.size(), 8u) << cells[0];
    EXPECT_GT(std::stod(cells[6]), 0.0) << "half-cycle transport of " << cells[0];
  }
  EXPECT_EQ(formulas.size(), 3u);
}

TEST(SheetFlowCommand, TheReportRefusesAnUnfinishedRunByNameUnlessAskedForTheScoredCyclesSoFar) {
  TempFolder tmp;
  write_text(tmp.path() / "flat.toml", tiny_sheet_flow(0.0, "flat"));
  write_text(tmp.path() / "steep.toml", tiny_sheet_flow(0.1, "steep"));
  ASSERT_EQ(sheetflow_in(tmp.path(), "sheet-flow -q --no-plot flat.toml").exit_code, 0);
  // Stopped after the scored period's first half cycle (settle 0.02 s, discarded period to 0.12 s).
  ASSERT_EQ(sheetflow_in(tmp.path(), "sheet-flow -q --no-plot steep.toml --stop-at-s 0.19").exit_code, 0);
  ASSERT_FALSE(fs::exists(tmp.path() / "steep" / "summary.json"));
  const RunResult refused = sheetflow_in(tmp.path(), "report -o report flat steep");
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.err.find("steep: an unfinished run"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--partial"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "report" / "figure4.csv"));
  const RunResult rep = sheetflow_in(tmp.path(), "report --partial -o report flat steep");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const auto rows = text_rows_of(read_text(tmp.path() / "report" / "figure4.csv"));
  ASSERT_EQ(rows.size(), 2u);  // spheres on both slopes, sorted by slope
  ASSERT_EQ(rows[0].size(), 9u);
  EXPECT_EQ(rows[0][0], "spheres");
  EXPECT_EQ(std::stod(rows[0][1]), 0.0);
  EXPECT_EQ(std::stod(rows[1][1]), 0.1);
  EXPECT_EQ(rows[0][4], "1");  // n: the finished run's one scored first half cycle
  EXPECT_EQ(rows[1][4], "1");  // the unfinished run's one so far
  EXPECT_EQ(rows[0][8], "1");  // finished
  EXPECT_EQ(rows[1][8], "0");  // unfinished
  // The unfinished run's Q is the scored first half cycle of its cycles.csv.partial.
  int scored = 0;
  for (const auto& row : text_rows_of(read_text(tmp.path() / "steep" / "cycles.csv.partial")))
    if (row[1] == "first_half" && row[2] == "1") {
      EXPECT_NEAR(std::stod(rows[1][2]), std::stod(row[5]), 1e-12 * std::abs(std::stod(row[5])));
      ++scored;
    }
  EXPECT_EQ(scored, 1);
  const RunResult not_a_run = sheetflow_in(tmp.path(), "report --partial -o report flat report");
  EXPECT_NE(not_a_run.exit_code, 0);
  EXPECT_NE(not_a_run.err.find("not a sheet-flow run folder"), std::string::npos) << not_a_run.err;
}

TEST(SheetFlowCommand, ARunStoppedWithACheckpointAndContinuedWritesExactlyTheUninterruptedRunsFiles) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_sheet_flow(0.1, "out"));
  ASSERT_EQ(sheetflow_in(tmp.path(), "sheet-flow -q --no-plot case.toml -o whole").exit_code, 0);
  // Stopped in the settling, then in the scored period, then run to the end.
  for (const char* stop : {" --stop-at-s 0.01", " --stop-at-s 0.17", ""}) {
    const RunResult r = sheetflow_in(tmp.path(), std::string("sheet-flow -q --no-plot case.toml -o parts") + stop);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    if (*stop) {
      EXPECT_NE(r.out.find("checkpoint"), std::string::npos) << r.out;
      EXPECT_TRUE(fs::exists(tmp.path() / "parts" / "checkpoint.bin"));
      EXPECT_FALSE(fs::exists(tmp.path() / "parts" / "flux.csv")) << "no result before the run is complete";
    }
  }
  for (const char* f : {"flux.csv", "cycles.csv", "profiles.csv", "final_state.csv"})
    EXPECT_EQ(read_text(tmp.path() / "parts" / f), read_text(tmp.path() / "whole" / f)) << f;
  EXPECT_FALSE(fs::exists(tmp.path() / "parts" / "checkpoint.bin")) << "a complete run leaves no checkpoint";
}

TEST(SheetFlowCommand, ATerminatedRunCheckpointsAndContinuesExactly) {
  TempFolder tmp;
  std::string text = tiny_sheet_flow(0.05, "out");
  text.replace(text.find("periods = 2"), 11, "periods = 6");  // long enough to be running at the signal
  write_text(tmp.path() / "case.toml", text);
  ASSERT_EQ(sheetflow_in(tmp.path(), "sheet-flow -q --no-plot case.toml -o whole").exit_code, 0);
  const std::string cmd = "cd '" + tmp.path().string() + "' && { '" + std::string(SHEETFLOW_BINARY) + "'" +
                          " sheet-flow -q --no-plot case.toml -o parts >out.txt 2>err.txt & pid=$!; "
                          // The signal comes once the wave has run a sixth of its course (20 rows of flux of
                          // 124), not after a fixed time, which a fast build could outrun.
                          "f=parts/flux.csv.partial; for i in $(seq 3000); do "
                          "[ -f $f ] && [ $(wc -l < $f) -ge 20 ] && break; sleep 0.02; done; "
                          "kill -TERM $pid; wait $pid; echo $? >code.txt; }";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  ASSERT_TRUE(fs::exists(tmp.path() / "parts" / "checkpoint.bin")) << read_text(tmp.path() / "err.txt");
  EXPECT_EQ(read_text(tmp.path() / "code.txt"), "143\n") << read_text(tmp.path() / "err.txt");
  EXPECT_NE(read_text(tmp.path() / "err.txt").find("stopped by signal 15"), std::string::npos);
  ASSERT_EQ(sheetflow_in(tmp.path(), "sheet-flow -q --no-plot case.toml -o parts").exit_code, 0);
  for (const char* f : {"flux.csv", "cycles.csv", "profiles.csv", "final_state.csv"})
    EXPECT_EQ(read_text(tmp.path() / "parts" / f), read_text(tmp.path() / "whole" / f)) << f;
}

TEST(SheetFlowCommand, ACorruptCheckpointIsRefusedNamingIt) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_sheet_flow(0.0, "out"));
  ASSERT_EQ(sheetflow_in(tmp.path(), "sheet-flow -q --no-plot case.toml --stop-at-s 0.05").exit_code, 0);
  const fs::path ck = tmp.path() / "out" / "checkpoint.bin";
  const std::string bytes = read_text(ck);
  write_text(ck, bytes.substr(0, bytes.size() / 2));
  const RunResult r = sheetflow_in(tmp.path(), "sheet-flow -q --no-plot case.toml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("checkpoint.bin"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("damaged"), std::string::npos) << r.err;
  // --overwrite starts again from the beginning.
  EXPECT_EQ(sheetflow_in(tmp.path(), "sheet-flow -q --no-plot --overwrite case.toml").exit_code, 0);
}

TEST(SheetFlowCommand, ACaseWithoutASheetFlowTableIsRefused) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", "[fluid]\n");
  const RunResult r = sheetflow_in(tmp.path(), "sheet-flow case.toml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("[sheet_flow]"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace sheetflow
