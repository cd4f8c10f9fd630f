// `sheetflow sweep`: one table whatever runs the cases (one worker, two, or two MPI ranks), a failing case that
// does not stop the others, a sweep killed midway whose rerun completes every case exactly once, the table
// rebuilt on demand, and the sweeps' folders feeding the figure commands.
#include <gtest/gtest.h>

#include <algorithm>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "sheetflow_binary.hpp"

namespace sheetflow {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::RunResult;
using testing::sheetflow_in;
using testing::shell_in;
using testing::TempFolder;
using testing::write_text;

// Twenty composites falling onto a rough base: a fraction of a second per case.
std::string tiny_case(const std::string& duration_s) {
  return "title = \"tiny\"\nseed = 1\n[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.02\n"
         "[fixed_layer]\nball_diameter_m = 0.001\n"
         "[[grains]]\ncount = 20\nshape = \"composite\"\nr2_over_r1 = 0.5\ngamma2 = \"0.625pi\"\ndiameter_m = 0.001\n"
         "placement = \"random\"\nz_min_m = 0.0012\nz_max_m = 0.008\n"
         "[time]\nduration_s = " +
         duration_s + "\n[output]\ninterval_s = 0.005\nsnapshot_interval_s = 0\n";
}

// Two frictions x two seeds of the tiny case (`extra`: more top-level keys of the sweep file).
void write_friction_sweep(const fs::path& dir, const std::string& duration_s,
                          const std::string& extra = "repeats = 2\n") {
  write_text(dir / "base.toml", tiny_case(duration_s));
  write_text(dir / "s.sweep.toml",
             "base = \"base.toml\"\ncommand = \"run\"\n" + extra + "[[vary]]\n\"material.friction\" = [0.3, 0.6]\n");
}

// The `state = '...'` of a case's status.toml ("" without one).
std::string state_of(const fs::path& case_dir) {
  const std::string s = read_text(case_dir / "status.toml");
  const auto at = s.find("state = '");
  return at == std::string::npos ? "" : s.substr(at + 9, s.find('\'', at + 9) - at - 9);
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// OpenMPI refuses root without the first two (CI runs as root); --oversubscribe: two ranks on fewer free cores;
// --bind-to none: the ranks' cases are not all pinned to one core. In the sanitizer build OpenMPI's own
// allocations at exit would count as leaks: they are suppressed by library (lsan_openmpi.supp), which needs
// whole stacks (slow unwinding) and OpenMPI's components kept loaded; nothing of this matters elsewhere.
std::string mpirun_two() {
  std::string env = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ";
  env += "OMPI_MCA_mca_base_component_disable_dlclose=1 PMIX_MCA_mca_base_component_disable_dlclose=1 ";
  env += "ASAN_OPTIONS=\"${ASAN_OPTIONS:-}:fast_unwind_on_malloc=0\" ";
  env += "LSAN_OPTIONS=\"${LSAN_OPTIONS:-}:print_suppressions=0:suppressions=";
  env += SHEETFLOW_SOURCE_DIR;
  env += "/tests/app/lsan_openmpi.supp\" ";
  return env + "mpirun -n 2 --oversubscribe --bind-to none '" + std::string(SHEETFLOW_BINARY) + "' ";
}

bool have_mpirun() {
  return std::system("command -v mpirun >/dev/null 2>&1") == 0;
}

TEST(Sweep, TwoLocalWorkersAndTwoMpiRanksGiveTheSerialSweepCsvByteForByte) {
  TempFolder tmp;
  write_friction_sweep(tmp.path(), "0.01");
  RunResult r = sheetflow_in(tmp.path(), "sweep s.sweep.toml -o serial -w 1 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("4 of 4 cases done"), std::string::npos) << r.out;
  r = sheetflow_in(tmp.path(), "sweep s.sweep.toml -o workers -w 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string table = read_text(tmp.path() / "serial" / "sweep.csv");
  EXPECT_EQ(read_text(tmp.path() / "workers" / "sweep.csv"), table);
  EXPECT_EQ(count_of(table, ",done,"), 4u) << table;
  EXPECT_EQ(table.substr(0, table.find('\n')).substr(0, 42), "case,status,material.friction,seed,title,m");
  for (const char* name : {"friction0.3_seed1", "friction0.3_seed2", "friction0.6_seed1", "friction0.6_seed2"}) {
    const fs::path dir = tmp.path() / "workers" / "cases" / name;
    EXPECT_EQ(state_of(dir), "done") << name;
    for (const char* f : {"case.toml", "summary.json", "timeseries.csv", "stdout.log", "stderr.log"})
      EXPECT_TRUE(fs::exists(dir / f)) << name << "/" << f;
  }

  if (!have_mpirun())
    GTEST_SKIP() << "two workers agree; no mpirun for the MPI part (Debian: apt-get install openmpi-bin)";
  r = shell_in(tmp.path(), mpirun_two() + "sweep s.sweep.toml -o mpi -w 1 -q");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(read_text(tmp.path() / "mpi" / "sweep.csv"), table);
  std::string ranks;
  for (const auto& e : fs::directory_iterator(tmp.path() / "mpi" / "cases"))
    ranks += read_text(e.path() / "status.toml");
  EXPECT_NE(ranks.find("rank = 0"), std::string::npos) << "rank 0 runs cases too";
  EXPECT_NE(ranks.find("rank = 1"), std::string::npos) << "rank 1 asked rank 0 for cases";
}

TEST(Sweep, AFailingCaseIsRecordedWithItsErrorAndTheOthersFinish) {
  TempFolder tmp;
  write_text(tmp.path() / "base.toml", tiny_case("0.012"));
  // 0.2 N/m: the falling grains sink into each other, and the run-time guard stops that case.
  write_text(tmp.path() / "s.sweep.toml",
             "base = \"base.toml\"\ncommand = \"run\"\nworkers = 2\n[[vary]]\nname = \"kn\"\n"
             "\"material.normal_stiffness_N_per_m\" = [0.2, 8000, 9000]\n");
  RunResult r = sheetflow_in(tmp.path(), "sweep s.sweep.toml -o out");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("2 of 3 cases done, 1 failed"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("kn0.2 failed"), std::string::npos) << r.err;
  const std::string table = read_text(tmp.path() / "out" / "sweep.csv");
  EXPECT_NE(table.find("kn0.2,failed,0.2,"), std::string::npos) << table;
  EXPECT_NE(table.find("a contact overlaps by"), std::string::npos) << table;
  EXPECT_NE(table.find("kn8000,done,"), std::string::npos) << table;
  EXPECT_NE(table.find("kn9000,done,"), std::string::npos) << table;
  const std::string status = read_text(tmp.path() / "out" / "cases" / "kn0.2" / "status.toml");
  EXPECT_NE(status.find("state = 'failed'"), std::string::npos) << status;
  EXPECT_NE(status.find("Raise material.normal_stiffness_N_per_m"), std::string::npos) << status;
  // A rerun keeps the failure (it would fail again); --retry-failed runs it again.
  r = sheetflow_in(tmp.path(), "sweep s.sweep.toml -o out");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("0 to run, 1 failed earlier"), std::string::npos) << r.err;
  r = sheetflow_in(tmp.path(), "sweep s.sweep.toml -o out --retry-failed -q");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(read_text(tmp.path() / "out" / "cases" / "kn0.2" / "status.toml").find("attempts = 2"), std::string::npos);
  EXPECT_NE(read_text(tmp.path() / "out" / "cases" / "kn8000" / "status.toml").find("attempts = 1"), std::string::npos);
}

// A sweep of four cases killed by `kill` (a shell command; $(cat sweep.pid) is the sweep's pid) once the first
// case is done, then rerun at once with the same command: every case completes exactly once.
void kill_midway_and_rerun(const std::string& kill, bool cases_die_with_it) {
  TempFolder tmp;
  write_friction_sweep(tmp.path(), "0.03", "repeats = 2\ncheckpoint_steps = 1000\nworkers = 2\n");
  const std::string start = "{ setsid '" + std::string(SHEETFLOW_BINARY) +
                            "' sweep s.sweep.toml -o out -q >run1.log 2>&1 & echo $! >sweep.pid; }";
  ASSERT_EQ(shell_in(tmp.path(), start).exit_code, 0);
  // procps kill: the shell's own (dash) takes no process group.
  const std::string kill_group = "/bin/kill -KILL -- -$(cat sweep.pid) 2>/dev/null; sleep 0.2";
  struct KillOnExit {  // also when an assertion below ends the test early
    const fs::path& dir;
    const std::string& command;
    ~KillOnExit() { shell_in(dir, command); }
  } kill_on_exit{tmp.path(), kill_group};
  const fs::path cases = tmp.path() / "out" / "cases";
  const std::vector<std::string> names{"friction0.3_seed1", "friction0.3_seed2", "friction0.6_seed1",
                                       "friction0.6_seed2"};
  std::size_t done = 0;
  for (int k = 0; k < 6000 && done == 0; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    for (const auto& n : names) done += state_of(cases / n) == "done";
  }
  ASSERT_EQ(shell_in(tmp.path(), kill).exit_code, 0);
  ASSERT_GE(done, 1u) << read_text(tmp.path() / "run1.log");
  std::vector<std::string> finished, checkpointed;
  for (const auto& n : names) {
    if (fs::exists(cases / n / "summary.json"))
      finished.push_back(n);
    else if (fs::exists(cases / n / "checkpoint.bin"))
      checkpointed.push_back(n);
  }
  ASSERT_LT(finished.size(), names.size()) << "the kill came too late to test anything";

  const RunResult r = sheetflow_in(tmp.path(), "sweep s.sweep.toml -o out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  if (cases_die_with_it) {  // else cases may finish between the kill and the rerun
    EXPECT_NE(r.err.find(std::to_string(finished.size()) + " done, " + std::to_string(4 - finished.size()) + " to run"),
              std::string::npos)
        << r.err;
  }
  for (const auto& n : names) {
    EXPECT_EQ(state_of(cases / n), "done") << n;
    const std::size_t completions = count_of(read_text(cases / n / "stdout.log"), "\nresults: ");
    // A case whose outputs were whole at the kill may have died before printing its last line. Killed alone,
    // a case still running after the check above may also make its outputs whole and then die of the SIGTERM
    // its sweep's death sent, unprinted (the rerun then finds it done and does not run it): seen once on a
    // loaded machine under ASan. Done, and never completed twice, is what holds in every case.
    const bool may_be_unprinted =
        std::find(finished.begin(), finished.end(), n) != finished.end() || !cases_die_with_it;
    EXPECT_TRUE(fs::exists(cases / n / "summary.json")) << n;
    if (may_be_unprinted)
      EXPECT_LE(completions, 1u) << n << ": completed at most once";
    else
      EXPECT_EQ(completions, 1u) << n << ": completed exactly once";
  }
  for (const auto& n : finished)
    EXPECT_NE(read_text(cases / n / "status.toml").find("attempts = 1"), std::string::npos) << n << " was not rerun";
  // (Killed alone, a sweep's cases stop on their own, or finish first if they are near their end.)
  if (cases_die_with_it) {
    for (const auto& n : checkpointed)
      EXPECT_NE(read_text(cases / n / "stderr.log").find("continuing from"), std::string::npos) << n << ": resumed";
  }
  // Resumed bit for bit: the table of a sweep never interrupted.
  ASSERT_EQ(sheetflow_in(tmp.path(), "sweep s.sweep.toml -o whole -q -w 2").exit_code, 0);
  EXPECT_EQ(read_text(tmp.path() / "out" / "sweep.csv"), read_text(tmp.path() / "whole" / "sweep.csv"));
}

TEST(Sweep, ASweepKilledMidwayWithItsCasesAndRerunCompletesEveryCaseExactlyOnce) {
  kill_midway_and_rerun("/bin/kill -KILL -- -$(cat sweep.pid) 2>/dev/null; sleep 0.2", true);  // the process group
}

// The sweep process alone: its cases get SIGTERM from its death and checkpoint while the rerun starts, so the
// rerun's cases wait for their folders' locks (and do not run a case that finished meanwhile again).
TEST(Sweep, ASweepKilledAloneAndRerunAtOnceCompletesEveryCaseExactlyOnce) {
  kill_midway_and_rerun("kill -KILL $(cat sweep.pid)", false);
}

TEST(Sweep, CollectRebuildsTheTableFromTheCaseFoldersAndTheFolderStandsForItsSweepFile) {
  TempFolder tmp;
  write_friction_sweep(tmp.path(), "0.01", "");
  ASSERT_EQ(sheetflow_in(tmp.path(), "sweep s.sweep.toml -o out -q").exit_code, 0);
  const std::string table = read_text(tmp.path() / "out" / "sweep.csv");
  fs::remove(tmp.path() / "out" / "sweep.csv");
  RunResult r = sheetflow_in(tmp.path(), "sweep out --collect");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(tmp.path() / "out" / "sweep.csv"), table);
  // One case's results removed: the folder alone reruns it (the base case is not needed any more).
  fs::remove(tmp.path() / "base.toml");
  fs::remove(tmp.path() / "out" / "cases" / "friction0.6" / "summary.json");
  r = sheetflow_in(tmp.path(), "sweep s.sweep.toml --collect -o out");
  EXPECT_NE(r.exit_code, 0) << "the sweep file needs its base case";
  r = sheetflow_in(tmp.path(), "sweep out --collect");
  EXPECT_NE(r.out.find("1 of 2 cases done"), std::string::npos) << r.out;
  r = sheetflow_in(tmp.path(), "sweep out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("1 done, 1 to run"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(tmp.path() / "out" / "sweep.csv"), table);
}

TEST(Sweep, OnlyRunsTheNamedCasesAndTheRestRunLaterGiveTheWholeSweepsTable) {
  TempFolder tmp;
  write_friction_sweep(tmp.path(), "0.01");
  ASSERT_EQ(sheetflow_in(tmp.path(), "sweep s.sweep.toml -o whole -q").exit_code, 0);
  // Cases friction0.3_seed1, friction0.3_seed2, friction0.6_seed1, friction0.6_seed2.
  RunResult r = sheetflow_in(tmp.path(), "sweep s.sweep.toml -o part --only 'friction0.3_*' friction0.6_seed2");
  ASSERT_EQ(r.exit_code, 0) << "the cases asked for all finished: " << r.err;
  EXPECT_NE(r.err.find("0 done, 3 to run, 1 left out by --only"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("3 of 4 cases done, 1 not started"), std::string::npos) << r.out;
  EXPECT_EQ(state_of(tmp.path() / "part" / "cases" / "friction0.6_seed1"), "");
  r = sheetflow_in(tmp.path(), "sweep part --only nosuchcase");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--only nosuchcase: no case of part has that name (see the names with --list)"),
            std::string::npos)
      << r.err;
  r = sheetflow_in(tmp.path(), "sweep part -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(tmp.path() / "part" / "sweep.csv"), read_text(tmp.path() / "whole" / "sweep.csv"));
}

TEST(Sweep, AFolderHoldingOtherCasesOfTheSameNamesIsRefusedBeforeAnythingRuns) {
  TempFolder tmp;
  write_friction_sweep(tmp.path(), "0.01", "");
  ASSERT_EQ(sheetflow_in(tmp.path(), "sweep s.sweep.toml -o out -q").exit_code, 0);
  write_text(tmp.path() / "base.toml", tiny_case("0.02"));
  const RunResult r = sheetflow_in(tmp.path(), "sweep s.sweep.toml -o out");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("out holds cases of the same names but other contents (friction0.3, friction0.6)"),
            std::string::npos)
      << r.err;
}

TEST(Sweep, AFolderThatNoSweepWroteIsRefused) {
  TempFolder tmp;
  fs::create_directories(tmp.path() / "x");
  const RunResult r = sheetflow_in(tmp.path(), "sweep x");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("x/sweep.resolved.toml is missing: x is not a sweep folder (give the sweep file, or the "
                       "folder a sweep wrote)"),
            std::string::npos)
      << r.err;
}

TEST(Sweep, ACriticalAngleSweepFeedsFigure3AndASheetFlowSweepFeedsFigures4And5) {
  TempFolder tmp;
  write_text(
      tmp.path() / "ca.toml",
      "seed = 5\n[domain]\nlength_x_m = 0.04\nlength_y_m = 0.02\nheight_m = 0.08\n[fixed_row]\n"
      "ball_diameter_m = 0.005\n[[grains]]\ncount = 12\nr1_m = 0.0025\nplacement = \"random\"\nz_min_m = 0.0055\n"
      "[critical_angle]\nsettle_s = 0.15\nstep_deg = 10.0\nhold_s = 0.03\ncoarse_step_deg = 20.0\n"
      "repose_step_deg = 20.0\n");
  write_text(tmp.path() / "ca.sweep.toml",
             "base = \"ca.toml\"\ncommand = \"critical-angle\"\nworkers = 2\n"
             "[set]\ncritical_angle.repeats = 1\n[[vary]]\nname = \"gamma\"\n"
             "\"critical_angle.gamma2\" = [[\"0pi\"], [\"0.625pi\"]]\n");
  RunResult r = sheetflow_in(tmp.path(), "sweep ca.sweep.toml -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string table = read_text(tmp.path() / "runs" / "ca" / "sweep.csv");
  EXPECT_EQ(table.substr(0, 64), "case,status,critical_angle.gamma2,r2_over_r1,gamma2_rad,gamma2_o");
  EXPECT_NE(table.find("\ngamma0.625pi,done,0.625pi,0.5,1.9634954084936207,0.625,"), std::string::npos) << table;
  r = sheetflow_in(tmp.path(), "plot runs/ca");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(tmp.path() / "runs" / "ca" / "figure3.png")) << r.out;

  const std::string sheet_flow =
      "[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.02\n[fixed_layer]\nball_diameter_m = 0.001\n"
      "[[grains]]\ncount = 12\nSHAPE\ndiameter_m = 0.001\nplacement = \"random\"\nz_min_m = 0.0012\nz_max_m = 0.006\n"
      "[fluid]\nslabs = 20\n[fluid.free_stream]\nkind = \"sine\"\namplitude_m_per_s = 0.8\nperiod_s = 0.02\n"
      "[sheet_flow]\nsettle_s = 0.01\nperiods = 2\ndiscarded_periods = 1\nprofile_phases = 4\n"
      "[output]\ninterval_s = 0.005\nsnapshot_interval_s = 0\n";
  const auto with = [&](const std::string& shape) {
    std::string t = sheet_flow;
    return t.replace(t.find("SHAPE"), 5, shape);
  };
  write_text(tmp.path() / "spheres.toml", with("shape = \"sphere\""));
  write_text(tmp.path() / "composites.toml", with("shape = \"composite\"\nr2_over_r1 = 0.5\ngamma2 = \"0.625pi\""));
  write_text(tmp.path() / "sf.sweep.toml",
             "command = \"sheet-flow\"\nworkers = 2\n[[vary]]\nname = \"shape\"\n"
             "label = [\"spheres\", \"composites\"]\n"
             "base = [\"spheres.toml\", \"composites.toml\"]\n");
  r = sheetflow_in(tmp.path(), "sweep sf.sweep.toml -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = sheetflow_in(tmp.path(), "report runs/sf");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string figure4 = read_text(tmp.path() / "runs" / "sf" / "figure4.csv");
  EXPECT_NE(figure4.find("composites,0,"), std::string::npos) << figure4;
  EXPECT_NE(figure4.find("runs/sf/cases/spheres"), std::string::npos) << figure4;
  EXPECT_TRUE(fs::is_regular_file(tmp.path() / "runs" / "sf" / "figure5.png"));
}

}  // namespace
}  // namespace sheetflow
