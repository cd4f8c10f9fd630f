// Runs that survive: stopped, signalled or killed (kill -9, also half-way through writing a checkpoint or a
// snapshot frame), then continued by `sheetflow resume`, they end with exactly the files of an uninterrupted
// run; damaged checkpoints and checkpoints of another version are refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "run_files.hpp"
#include "sheetflow_binary.hpp"

namespace sheetflow {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::RunResult;
using testing::sheetflow_in;
using testing::TempFolder;
using testing::write_text;
using testing::expect_same_results;

// Forty two-ball grains falling onto a rough base in a small periodic box: contacts, rotation, springs.
std::string tiny_dry_run(double duration_s = 0.1) {
  return "[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.02\n"
         "[fixed_layer]\nball_diameter_m = 0.001\n"
         "[[grains]]\ncount = 40\nshape = \"composite\"\nr2_over_r1 = 0.5\ngamma2 = \"0.625pi\"\n"
         "diameter_m = 0.001\nplacement = \"random\"\nz_min_m = 0.0012\nz_max_m = 0.008\n"
         "[time]\nduration_s = " + std::to_string(duration_s) + "\n[output]\ninterval_s = 0.002\nsnapshot_interval_s = 0.01\n";
}

std::string tiny_sheet_flow() {
  return "[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.02\nbed_slope = 0.05\n"
         "[fixed_layer]\nball_diameter_m = 0.001\n"
         "[[grains]]\ncount = 40\nshape = \"sphere\"\ndiameter_m = 0.001\nplacement = \"random\"\nz_min_m = 0.0012\n"
         "z_max_m = 0.008\n[fluid]\nslabs = 20\n[fluid.free_stream]\nkind = \"sine\"\namplitude_m_per_s = 0.8\n"
         "period_s = 0.1\n[sheet_flow]\nsettle_s = 0.02\nperiods = 2\ndiscarded_periods = 1\nprofile_phases = 4\n"
         "[output]\ninterval_s = 0.005\nsnapshot_interval_s = 0.02\n";
}

const std::vector<std::string> kRunFiles{"timeseries.csv", "final_state.csv"};
const std::vector<std::string> kSheetFlowFiles{"flux.csv", "cycles.csv", "profiles.csv", "final_state.csv"};

// Runs `sheetflow ARGS` in `dir` with extra environment, returning the shell's status word.
int sheetflow_with_env(const fs::path& dir, const std::string& env, const std::string& args) {
  const std::string cmd = "cd '" + dir.string() + "' && " + env + " '" + SHEETFLOW_BINARY + "' " + args +
                          " >/dev/null 2>&1";
  return std::system(cmd.c_str());
}

TEST(Resume, ARunStoppedTwiceAndResumedEndsWithExactlyTheFilesOfAnUninterruptedRun) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_dry_run());
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml -o whole").exit_code, 0);
  RunResult r = sheetflow_in(tmp.path(), "run -q case.toml -o parts --stop-at-s 0.033");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("sheetflow resume parts"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(tmp.path() / "parts" / "snapshots.xdmf")) << "an unfinished run can be opened";
  EXPECT_FALSE(fs::exists(tmp.path() / "parts" / "snapshots.h5")) << "no finished file before the end";
  r = sheetflow_in(tmp.path(), "resume -q parts --stop-at-s 0.061");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = sheetflow_in(tmp.path(), "resume -q parts");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_results(tmp.path() / "whole", tmp.path() / "parts", kRunFiles);
  r = sheetflow_in(tmp.path(), "resume parts");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("nothing to resume"), std::string::npos) << r.out;
}

TEST(Resume, TwoThreadRunsResumeBitForBitAtTheirThreadCount) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_dry_run());
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q --threads 2 case.toml -o whole").exit_code, 0);
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q --threads 2 case.toml -o parts --stop-at-s 0.051").exit_code, 0);
  EXPECT_NE(read_text(tmp.path() / "parts" / "run.toml").find("threads = 2"), std::string::npos);
  ASSERT_EQ(sheetflow_in(tmp.path(), "resume -q parts").exit_code, 0);
  expect_same_results(tmp.path() / "whole", tmp.path() / "parts", kRunFiles);
}

TEST(Resume, ARunContinuedOnMoreThreadsSaysSoRecordsItAndEndsWhole) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_dry_run());
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml -o whole").exit_code, 0);
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml -o parts --stop-at-s 0.051").exit_code, 0);
  const RunResult r = sheetflow_in(tmp.path(), "resume parts --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("not bit for bit"), std::string::npos) << "the change is announced: " << r.err;
  EXPECT_NE(read_text(tmp.path() / "parts" / "run.toml").find("threads = 2"), std::string::npos)
      << "a later resume continues on the new count";
  EXPECT_FALSE(fs::exists(tmp.path() / "parts" / "checkpoint.bin"));
  const std::string a = read_text(tmp.path() / "whole" / "timeseries.csv");
  const std::string b = read_text(tmp.path() / "parts" / "timeseries.csv");
  EXPECT_EQ(std::count(b.begin(), b.end(), '\n'), std::count(a.begin(), a.end(), '\n')) << "every output time";
  EXPECT_EQ(b.substr(0, a.size() / 3), a.substr(0, a.size() / 3)) << "the part before the stop is untouched";
}

TEST(Resume, ASheetFlowRunKilledHalfWayThroughWritingACheckpointResumesFromThePreviousOne) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_sheet_flow());
  ASSERT_EQ(sheetflow_in(tmp.path(), "sheet-flow -q --no-plot case.toml -o whole").exit_code, 0);
  // Checkpoints every 20 000 steps; killed with half of the second on disk.
  const int status = sheetflow_with_env(tmp.path(), "SHEETFLOW_KILL_AT='atomic-write checkpoint.bin:2'",
                                        "sheet-flow -q --no-plot case.toml -o parts --checkpoint-steps 20000");
  ASSERT_TRUE(WIFSIGNALED(status) || WEXITSTATUS(status) == 128 + 9) << "status " << status;
  bool torn = false;
  for (const auto& e : fs::directory_iterator(tmp.path() / "parts"))
    torn = torn || e.path().filename().string().rfind("checkpoint.bin.tmp.", 0) == 0;
  EXPECT_TRUE(torn) << "the kill came while a checkpoint was being written";
  ASSERT_TRUE(fs::exists(tmp.path() / "parts" / "checkpoint.bin")) << "the previous checkpoint is intact";
  const RunResult r = sheetflow_in(tmp.path(), "resume -q parts");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_results(tmp.path() / "whole", tmp.path() / "parts", kSheetFlowFiles);
}

TEST(Resume, ASheetFlowRunMovedWithoutItsSnapshotFileContinuesWithANewOneFromTheCheckpoint) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_sheet_flow());
  ASSERT_EQ(sheetflow_in(tmp.path(), "sheet-flow -q --no-plot case.toml -o whole").exit_code, 0);
  ASSERT_EQ(sheetflow_in(tmp.path(), "sheet-flow -q --no-plot case.toml -o parts --stop-at-s 0.07").exit_code, 0);
  fs::remove(tmp.path() / "parts" / "snapshots.h5.partial");  // the big file left behind when the folder moved
  RunResult r = sheetflow_in(tmp.path(), "resume -q parts");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("snapshots.h5.partial is missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--restart-snapshots"), std::string::npos) << "the error names the way on: " << r.err;
  r = sheetflow_in(tmp.path(), "resume parts --no-plot --restart-snapshots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("frames before it are not kept"), std::string::npos) << r.err;
  for (const auto& f : kSheetFlowFiles)
    EXPECT_EQ(read_text(tmp.path() / "parts" / f), read_text(tmp.path() / "whole" / f)) << f;
  // The new snapshot file holds the uninterrupted run's last frames, from the checkpoint's time on.
  const auto whole = testing::datasets_of(tmp.path() / "whole" / "snapshots.h5");
  const auto parts = testing::datasets_of(tmp.path() / "parts" / "snapshots.h5");
  ASSERT_EQ(parts.size(), whole.size());
  for (std::size_t k = 0; k < whole.size(); ++k) {
    const auto& [name, all] = whole[k];
    const auto& tail = parts[k].second;
    ASSERT_EQ(parts[k].first, name);
    ASSERT_LE(tail.size(), all.size()) << name;
    EXPECT_TRUE(std::equal(tail.begin(), tail.end(), all.end() - static_cast<std::ptrdiff_t>(tail.size()))) << name;
    if (name == "time") {
      ASSERT_FALSE(tail.empty());
      EXPECT_LT(tail.size(), all.size()) << "the frames before the checkpoint are gone";
      EXPECT_GE(tail.front(), 0.07 - 1e-9) << "the first kept frame is at or after the checkpoint";
    }
  }
}

TEST(Resume, ARunKilledHalfWayThroughASnapshotFrameResumesWithEveryFrameWhole) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_dry_run());
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml -o whole").exit_code, 0);
  // Frames at 0, 0.01, ...; checkpoints every 3000 steps; killed inside the fifth frame.
  const int status = sheetflow_with_env(tmp.path(), "SHEETFLOW_KILL_AT=snapshot-frame:5",
                                        "run -q case.toml -o parts --checkpoint-steps 3000");
  ASSERT_TRUE(WIFSIGNALED(status) || WEXITSTATUS(status) == 128 + 9) << "status " << status;
  ASSERT_TRUE(fs::exists(tmp.path() / "parts" / "snapshots.h5.partial"));
  const RunResult r = sheetflow_in(tmp.path(), "resume -q parts");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_results(tmp.path() / "whole", tmp.path() / "parts", kRunFiles);
}

TEST(Resume, ARunKilledAtRandomMomentsAndResumedEndsAsIfNeverStopped) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_dry_run(0.4));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml -o whole").exit_code, 0);
  std::mt19937 rng(20261214);
  // Each kill comes once the run has written a drawn number of its 202 output rows, plus a drawn pause, so
  // that it lands at a moment of the run's own course and not at a wall-clock time a fast machine outruns;
  // the last kill is due by row 160 plus 40 ms.
  std::uniform_int_distribution<int> extra_rows(0, 20), pause_ms(0, 40);
  const std::string bin = SHEETFLOW_BINARY;
  for (int k = 0; k < 4; ++k) {
    const std::string start = k == 0 ? "run -q case.toml -o parts --checkpoint-steps 1500" : "resume -q parts";
    const int rows = 20 + 40 * k + extra_rows(rng);
    const std::string cmd = "cd '" + tmp.path().string() + "' && { '" + bin + "' " + start +
                            " >/dev/null 2>&1 & pid=$!; f=parts/timeseries.csv.partial; while kill -0 $pid 2>/dev/null; "
                            "do [ -f $f ] && [ $(wc -l < $f) -ge " + std::to_string(rows) + " ] && break; sleep 0.01; "
                            "done; sleep " + std::to_string(pause_ms(rng) / 1000.0) +
                            "; kill -KILL $pid 2>/dev/null; wait $pid; } ; true";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
  }
  ASSERT_FALSE(fs::exists(tmp.path() / "parts" / "summary.json")) << "the kills came too late to test anything";
  const RunResult r = sheetflow_in(tmp.path(), "resume -q parts");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_results(tmp.path() / "whole", tmp.path() / "parts", kRunFiles);
}

TEST(Resume, ADamagedCheckpointIsRefusedNamingTheFile) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_dry_run());
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml -o out --stop-at-s 0.01").exit_code, 0);
  const fs::path ck = tmp.path() / "out" / "checkpoint.bin";
  std::string bytes = read_text(ck);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);  // one flipped bit
  write_text(ck, bytes);
  RunResult r = sheetflow_in(tmp.path(), "resume -q out");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("checkpoint.bin: damaged"), std::string::npos) << r.err;
  write_text(ck, bytes.substr(0, bytes.size() - 100));  // cut short, as by a full disk
  r = sheetflow_in(tmp.path(), "resume -q out");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("checkpoint.bin: damaged"), std::string::npos) << r.err;
}

TEST(Resume, ACheckpointOfAnotherVersionIsRefusedSayingWhichWroteIt) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_dry_run());
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml -o out --stop-at-s 0.01").exit_code, 0);
  const fs::path ck = tmp.path() / "out" / "checkpoint.bin";
  std::string bytes = read_text(ck);
  const std::string version = SHEETFLOW_VERSION;
  const auto at = bytes.find(version);
  ASSERT_NE(at, std::string::npos);
  const std::string other = version.substr(0, version.size() - 1) + (version.back() == '9' ? '8' : '9');
  bytes.replace(at, version.size(), other);
  write_text(ck, bytes);
  const RunResult r = sheetflow_in(tmp.path(), "resume -q out");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("written by sheetflow " + other), std::string::npos) << r.err;
}

TEST(Resume, AFolderThatIsNotARunIsRefused) {
  TempFolder tmp;
  fs::create_directories(tmp.path() / "empty");
  const RunResult r = sheetflow_in(tmp.path(), "resume empty");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("run.toml is missing"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace sheetflow
