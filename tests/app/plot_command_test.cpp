// `sheetflow plot RUN_DIR`: which figures a run folder's documented files give, unfinished runs drawn from their
// .partial files, and the failures that must not pass silently (no folder, no results, no matplotlib, a script
// that fails). Needs the python3 of the plot scripts with matplotlib, numpy and h5py (Debian's).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "sheetflow/app/plot_script.hpp"
#include "sheetflow/io/critical_angle_table.hpp"
#include "sheetflow/shape/composite_shape.hpp"
#include "sheetflow_binary.hpp"

namespace sheetflow {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::RunResult;
using testing::sheetflow_in;
using testing::TempFolder;
using testing::write_text;

// An environment variable set for the lifetime of the object (the tests' child processes inherit it).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_.empty())
      ::unsetenv(name_);
    else
      ::setenv(name_, old_.c_str(), 1);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::string old_;
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The figures `sheetflow plot` printed (one full path per stdout line), as file names.
std::vector<std::string> figures_listed(const RunResult& r) {
  std::vector<std::string> names;
  for (const auto& line : lines_of(r.out)) names.push_back(fs::path(line).filename().string());
  return names;
}

// The same without snapshot.png, which a run draws as well when it wrote snapshots.h5 (the snapshot writer is
// being added beside this command; whether a run writes one is not this file's business).
std::vector<std::string> figures_but_snapshot(const RunResult& r) {
  std::vector<std::string> names = figures_listed(r);
  names.erase(std::remove(names.begin(), names.end(), "snapshot.png"), names.end());
  return names;
}

bool listed(const RunResult& r, const fs::path& figure) {
  for (const auto& line : lines_of(r.out))
    if (line == figure.string()) return true;
  return false;
}

// Runs python code with the scripts' interpreter (files written by h5py); true on success.
bool python(const fs::path& dir, const std::string& code) {
  write_text(dir / ".make.py", code);
  const std::string cmd =
      "'" + app::plot_python() + "' '" + (dir / ".make.py").string() + "' >'" + (dir / ".make.txt").string() + "' 2>&1";
  const bool ok = std::system(cmd.c_str()) == 0;
  if (!ok) ADD_FAILURE() << read_text(dir / ".make.txt");
  fs::remove(dir / ".make.py");
  fs::remove(dir / ".make.txt");
  return ok;
}

// 12 spheres dropping onto a rough base for 0.02 s.
std::string small_run(const std::string& directory) {
  return "title = \"twelve spheres dropping\"\n"
         "[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.01\n"
         "[material]\nnormal_stiffness_N_per_m = 8000.0\n[fixed_layer]\nball_diameter_m = 0.001\n"
         "[[grains]]\ncount = 12\nshape = \"sphere\"\ndiameter_m = 0.001\nz_min_m = 0.0012\nz_max_m = 0.005\n"
         "[time]\nduration_s = 0.02\n[output]\ninterval_s = 0.005\ndirectory = \"" +
         directory + "\"\n";
}

// 40 spheres under two periods of a 0.1 s wave (as in fluid_run_test.cpp): seconds, not physics.
std::string tiny_sheet_flow(const std::string& directory) {
  return "[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.02\n"
         "[fixed_layer]\nball_diameter_m = 0.001\n"
         "[[grains]]\ncount = 40\nshape = \"sphere\"\ndiameter_m = 0.001\nplacement = \"random\"\nz_min_m = 0.0012\n"
         "z_max_m = 0.008\n[fluid]\nslabs = 20\n[fluid.free_stream]\nkind = \"sine\"\namplitude_m_per_s = 0.8\n"
         "period_s = 0.1\n[sheet_flow]\nsettle_s = 0.02\nperiods = 2\ndiscarded_periods = 1\nprofile_phases = 4\n"
         "[output]\ninterval_s = 0.005\ndirectory = \"" +
         directory + "\"\n";
}

// One finished repeat of the critical-angle experiment, as its row of critical_angle.csv.
std::string repeat_row(double gamma2_over_pi, std::uint64_t seed, double critical_deg) {
  CriticalAngleRow row;
  row.r2_over_r1 = 0.5;
  row.gamma2_rad = gamma2_over_pi * std::numbers::pi;
  row.seed = seed;
  row.critical_deg = critical_deg;
  row.failure_deg = critical_deg + 0.1;
  row.repose_deg = critical_deg - 4.0;
  row.failed = true;
  const CompositeShape shape = gamma2_over_pi == 0.0
                                   ? CompositeShape::sphere(0.0025)
                                   : CompositeShape::with_equivalent_diameter(0.005, 0.5, row.gamma2_rad);
  row.d_n_m = shape.equivalent_diameter();
  row.factors = shape.shape_factors();
  row.holds = 250;
  return to_csv_line(row) + "\n";
}

// A snapshots file in the documented layout (docs/PLOTS.md): three frames of 2 fixed balls and one composite of
// two balls drifting in +x out of the 4 mm periodic box, with the fluid.
std::string snapshot_maker(const std::string& file, bool with_fluid) {
  std::string code = R"(import h5py, numpy as np
F, B, N, S = 3, 3, 4, 5
with h5py.File(")" + file +
                     R"(", "w", libver="latest") as f:
    f.attrs["format"] = "sheetflow snapshots"
    f.attrs["format_version"] = 1
    f.attrs["sheetflow_version"] = "0.1.0"
    f.attrs["title"] = "one composite over two fixed balls"
    f.attrs["case_toml"] = "title = 'one composite'\n[domain]\nlength_x_m = 0.004\nlength_y_m = 0.004\n"
    def put(name, data, units):
        f.create_dataset(name, data=np.asarray(data)).attrs["units"] = units
    t = np.array([0.0, 0.1, 0.2])
    put("time", t, "s")
    put("step", np.arange(F, dtype=np.uint64) * 100, "1")
    drift = 0.003 * t[:, None]
    body = np.zeros((F, B, 3)); body[:, 0] = [0.001, 0.002, 0.0005]; body[:, 1] = [0.003, 0.002, 0.0005]
    body[:, 2, 0] = 0.0035 + drift[:, 0]; body[:, 2, 1] = 0.002; body[:, 2, 2] = 0.0016
    put("bodies/position", body, "m")
    put("bodies/orientation", np.tile([1.0, 0, 0, 0], (F, B, 1)), "1")
    vel = np.zeros((F, B, 3)); vel[:, 2, 0] = 0.03
    put("bodies/velocity", vel, "m/s")
    put("bodies/angular_velocity", np.zeros((F, B, 3)), "rad/s")
    put("bodies/shape_index", np.array([0, 0, 1], np.int32), "1")
    put("bodies/r1", [0.0005, 0.0005, 0.0005], "m")
    put("bodies/r2", [0.0, 0.0, 0.00025], "m")
    put("bodies/gamma2", [0.0, 0.0, 1.9635], "rad")
    put("bodies/volume_equivalent_diameter", [0.001, 0.001, 0.001], "m")
    put("bodies/mass", [1e-6, 1e-6, 1e-6], "kg")
    put("bodies/fixed", np.array([1, 1, 0], np.uint8), "1")
    balls = np.zeros((F, N, 3)); balls[:, :2] = body[:, :2]
    balls[:, 2] = body[:, 2] + [-0.0002, 0, 0]; balls[:, 3] = body[:, 2] + [0.0004, 0, 0]
    put("balls/position", balls, "m")
    put("balls/velocity", np.repeat(vel[:, [0, 1, 2, 2]], 1, axis=1), "m/s")
    put("balls/radius", [0.0005, 0.0005, 0.0005, 0.00025], "m")
    put("balls/body", np.array([0, 1, 2, 2], np.int32), "1")
)";
  if (with_fluid)
    code += R"(    z = (np.arange(S) + 0.5) * 0.001
    put("fluid/z", z, "m")
    put("fluid/velocity", np.outer([0.1, 0.2, 0.3], np.tanh(z / 0.002)), "m/s")
    put("fluid/solid_fraction", np.tile([0.6, 0.3, 0.05, 0, 0], (F, 1)), "1")
    put("fluid/eddy_viscosity", np.full((F, S), 1e-5), "m^2/s")
    put("fluid/free_stream_velocity", [0.1, 0.2, 0.3], "m/s")
)";
  return code;
}

TEST(PlotCommand, PlottingAFinishedRunWritesItsFiguresAndPrintsTheirFullPaths) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", small_run("out"));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml").exit_code, 0);
  const RunResult r = sheetflow_in(tmp.path(), "plot out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path out = fs::canonical(tmp.path() / "out");
  for (const char* figure : {"timeseries.png", "bed.png"}) {
    EXPECT_TRUE(fs::is_regular_file(out / figure)) << figure;
    EXPECT_GT(fs::file_size(out / figure), 10000u) << figure;
    EXPECT_TRUE(listed(r, out / figure)) << "stdout names " << (out / figure) << ":\n" << r.out;
  }
  EXPECT_EQ(figures_but_snapshot(r).size(), 2u) << "a dry run has no fluid.png:\n" << r.out;
}

TEST(PlotCommand, PlottingOnlyOneFigureDrawsOnlyThatOne) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", small_run("out"));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml").exit_code, 0);
  const RunResult r = sheetflow_in(tmp.path(), "plot out --only bed");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(figures_listed(r), std::vector<std::string>{"bed.png"});
  EXPECT_FALSE(fs::exists(tmp.path() / "out" / "timeseries.png"));
  const RunResult unknown = sheetflow_in(tmp.path(), "plot out --only figure9");
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.err.find("figure9"), std::string::npos) << unknown.err;
  const RunResult absent = sheetflow_in(tmp.path(), "plot out --only flux");
  EXPECT_NE(absent.exit_code, 0) << "a plain run has no flux.csv";
}

TEST(PlotCommand, PlottingAFolderWithNoResultsFailsAndNamesTheFolder) {
  TempFolder tmp;
  fs::create_directories(tmp.path() / "empty");
  write_text(tmp.path() / "empty" / "notes.txt", "not a result\n");
  const RunResult r = sheetflow_in(tmp.path(), "plot empty");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("empty holds no result files"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(PlotCommand, PlottingAFolderThatDoesNotExistFailsAndNamesIt) {
  TempFolder tmp;
  const RunResult r = sheetflow_in(tmp.path(), "plot no_such_run");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no_such_run: no such folder"), std::string::npos) << r.err;
}

TEST(PlotCommand, PlottingAnUnfinishedRunReadsItsPartialFilesAndSkipsATornLastLine) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", small_run("out"));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml").exit_code, 0);
  // What a killed run leaves: the rows so far as timeseries.csv.partial, its last row cut mid-number, and no
  // final state.
  const fs::path out = tmp.path() / "out";
  std::string rows = read_text(out / "timeseries.csv");
  rows.resize(rows.size() - 7);
  write_text(out / "timeseries.csv.partial", rows);
  fs::remove(out / "timeseries.csv");
  fs::remove(out / "final_state.csv");
  const bool snapshots = fs::exists(out / "snapshots.h5");
  if (snapshots) fs::rename(out / "snapshots.h5", out / "snapshots.h5.partial");
  const RunResult r = sheetflow_in(tmp.path(), "plot out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(figures_but_snapshot(r), std::vector<std::string>{"timeseries.png"});
  EXPECT_EQ(figures_listed(r).size(), snapshots ? 2u : 1u) << r.out;
  EXPECT_NE(r.err.find("bed.png skipped"), std::string::npos) << "says why there is no bed.png:\n" << r.err;
}

TEST(PlotCommand, PlottingAStoppedSheetFlowRunDrawsTheTransportAndProfilesFromItsPartialFiles) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_sheet_flow("sf"));
  ASSERT_EQ(sheetflow_in(tmp.path(), "sheet-flow -q --no-plot case.toml --stop-at-s 0.17").exit_code, 0);
  const fs::path sf = tmp.path() / "sf";
  ASSERT_TRUE(fs::exists(sf / "flux.csv.partial"));
  ASSERT_FALSE(fs::exists(sf / "flux.csv"));
  // A row being written when the run stopped.
  write_text(sf / "flux.csv.partial", read_text(sf / "flux.csv.partial") + "0.1725,1.525,0.7");
  write_text(sf / "profiles.csv.partial", read_text(sf / "profiles.csv.partial") + "1,0.5,0.17,");
  const RunResult r = sheetflow_in(tmp.path(), "plot sf");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto figures = figures_listed(r);
  for (const char* figure : {"flux.png", "profiles.png"}) {
    EXPECT_NE(std::find(figures.begin(), figures.end(), figure), figures.end()) << figure << ":\n" << r.out;
    EXPECT_TRUE(fs::is_regular_file(sf / figure)) << figure;
  }
  // The snapshot writer is being added beside this command: when the run leaves its file, it is drawn too.
  if (fs::exists(sf / "snapshots.h5.partial")) {
    EXPECT_NE(std::find(figures.begin(), figures.end(), "snapshot.png"), figures.end()) << r.out;
  }
}

TEST(PlotCommand, PlottingACriticalAngleSweepDrawsFigure3EvenBeforeTheSweepHasFinished) {
  TempFolder tmp;
  const fs::path done = tmp.path() / "done", going = tmp.path() / "going";
  fs::create_directories(done);
  write_text(done / "critical_angle.csv", critical_angle_csv_header() + "\n" + repeat_row(0.0, 1, 24.2) +
                                              repeat_row(0.0, 2, 21.8) + repeat_row(0.625, 1, 28.6) +
                                              repeat_row(0.625, 2, 25.9));
  const RunResult r = sheetflow_in(tmp.path(), "plot done");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(figures_listed(r), (std::vector<std::string>{"figure3.png", "figure3.csv"}));  // the figure, its table
  // Unfinished: only repeats/ holds the rows of the repeats done so far.
  fs::create_directories(going / "repeats");
  write_text(going / "repeats" / "ratio0.5_gamma0pi_seed1.csv",
             critical_angle_csv_header() + "\n" + repeat_row(0.0, 1, 24.2));
  write_text(going / "repeats" / "ratio0.5_gamma0pi_seed1.holds.csv", "phase,angle_deg\nbracket,0\n");
  const RunResult partial = sheetflow_in(tmp.path(), "plot going");
  ASSERT_EQ(partial.exit_code, 0) << partial.err;
  EXPECT_TRUE(fs::is_regular_file(going / "figure3.png"));
}

TEST(PlotCommand, PlottingSnapshotsDrawsTheBedAndTheFluidProfilesOfTheChosenFrame) {
  TempFolder tmp;
  fs::create_directories(tmp.path() / "run");
  ASSERT_TRUE(python(tmp.path(), snapshot_maker((tmp.path() / "run" / "snapshots.h5").string(), true)));
  const RunResult last = sheetflow_in(tmp.path(), "plot run");
  ASSERT_EQ(last.exit_code, 0) << last.err;
  EXPECT_EQ(figures_listed(last), std::vector<std::string>{"snapshot.png"});
  const RunResult first = sheetflow_in(tmp.path(), "plot run --frame 0");
  EXPECT_EQ(first.exit_code, 0) << first.err;
  const RunResult beyond = sheetflow_in(tmp.path(), "plot run --frame 3");
  EXPECT_NE(beyond.exit_code, 0) << "three frames: 0, 1, 2";
  EXPECT_NE(beyond.err.find("out of range"), std::string::npos) << beyond.err;
}

TEST(PlotCommand, PlottingTheSnapshotsOfAnUnfinishedRunReadsSnapshotsPartial) {
  TempFolder tmp;
  fs::create_directories(tmp.path() / "run");
  ASSERT_TRUE(python(tmp.path(), snapshot_maker((tmp.path() / "run" / "snapshots.h5.partial").string(), false)));
  const RunResult r = sheetflow_in(tmp.path(), "plot run --only snapshot");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(tmp.path() / "run" / "snapshot.png"));
}

TEST(PlotCommand, AFigureScriptThatFailsMakesPlotFail) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", small_run("out"));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml").exit_code, 0);
  fs::create_directories(tmp.path() / "tools");
  write_text(tmp.path() / "tools" / "plot_run.py", "import sys\nsys.exit('broken on purpose')\n");
  const ScopedEnv tools("SHEETFLOW_TOOLS", (tmp.path() / "tools").string());
  const RunResult r = sheetflow_in(tmp.path(), "plot out");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("plot_run.py"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("broken on purpose"), std::string::npos) << "the script's own message is shown:\n" << r.err;
}

TEST(PlotCommand, WithoutMatplotlibPlotFailsAndSaysWhatToInstall) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", small_run("out"));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml").exit_code, 0);
  // A python3 without matplotlib: every import fails.
  write_text(tmp.path() / "python3",
             "#!/bin/sh\necho \"ModuleNotFoundError: No module named 'matplotlib'\" >&2\nexit 1\n");
  fs::permissions(tmp.path() / "python3", fs::perms::owner_all);
  const ScopedEnv python("SHEETFLOW_PYTHON", (tmp.path() / "python3").string());
  const RunResult r = sheetflow_in(tmp.path(), "plot out");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("cannot import matplotlib"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("python3-matplotlib"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "out" / "timeseries.png"));
}

}  // namespace
}  // namespace sheetflow
