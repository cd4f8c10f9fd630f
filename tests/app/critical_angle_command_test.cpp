// `sheetflow critical-angle` on a tiny bed: the output folder, one row per repeat, and a rerun that
// keeps the finished repeats instead of running them again.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "sheetflow/io/critical_angle_table.hpp"
#include "sheetflow_binary.hpp"

namespace sheetflow {
namespace {

namespace fs = std::filesystem;

// 40 spheres or composites of R1 = 2.5 mm, very coarse and short holds: seconds, not physics.
const char* kTinyCase = R"(
seed = 5
[domain]
length_x_m = 0.04
length_y_m = 0.02
height_m = 0.08
[fixed_row]
ball_diameter_m = 0.005
[[grains]]
count = 40
r1_m = 0.0025
placement = "random"
z_min_m = 0.0055
[critical_angle]
gamma2 = ["0", "0.625pi"]
repeats = 2
settle_s = 0.3
step_deg = 5.0
hold_s = 0.05
coarse_step_deg = 15.0
max_deg = 60.0
repose_step_deg = 10.0
[output]
directory = "out"
)";

TEST(CriticalAngleCommand, WritesOneRowPerRepeatAndASummaryPerShape) {
  testing::TempFolder tmp;
  testing::write_text(tmp.path() / "case.toml", kTinyCase);
  const testing::RunResult r = testing::sheetflow_in(tmp.path(), "critical-angle case.toml -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path out = tmp.path() / "out";
  for (const char* f : {"case.resolved.toml", "critical_angle.csv", "summary.json", "figure3.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto rows = read_critical_angle_csv((out / "critical_angle.csv").string());
  ASSERT_TRUE(rows.has_value());
  ASSERT_EQ(rows->size(), 4u);
  EXPECT_EQ((*rows)[0].gamma2_rad, 0.0);
  EXPECT_NEAR((*rows)[0].factors.corey, 1.0, 1e-12);
  EXPECT_NEAR((*rows)[2].factors.corey, 0.8807, 1e-4);
  const std::string summary = testing::read_text(out / "summary.json");
  EXPECT_NE(summary.find("\"sphere\": true"), std::string::npos);
  EXPECT_NE(summary.find("\"n\": 2"), std::string::npos);
  EXPECT_NE(r.err.find("repeat 4 of 4 done"), std::string::npos) << r.err;
}

TEST(CriticalAngleCommand, ARerunKeepsFinishedRepeatsAndRunsOnlyTheMissingOnes) {
  testing::TempFolder tmp;
  testing::write_text(tmp.path() / "case.toml", kTinyCase);
  ASSERT_EQ(testing::sheetflow_in(tmp.path(), "critical-angle case.toml --no-plot").exit_code, 0);
  const fs::path repeats = tmp.path() / "out" / "repeats";
  const std::string kept = testing::read_text(repeats / "ratio0.5_gamma0pi_seed5.csv");
  fs::remove(repeats / "ratio0.5_gamma0.625pi_seed6.csv");  // as if killed during that repeat

  const testing::RunResult again = testing::sheetflow_in(tmp.path(), "critical-angle case.toml --no-plot");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("4 repeats (2 shapes), 1 to run"), std::string::npos) << again.err;
  EXPECT_EQ(testing::read_text(repeats / "ratio0.5_gamma0pi_seed5.csv"), kept);
  EXPECT_TRUE(fs::exists(repeats / "ratio0.5_gamma0.625pi_seed6.csv"));
}

// critical_angle.csv without its last column (wall_s: the wall-clock time of the repeat).
std::string without_wall_time(const std::string& csv) {
  std::string out;
  std::size_t at = 0;
  while (at < csv.size()) {
    const std::size_t end = csv.find('\n', at);
    const std::string line = csv.substr(at, end - at);
    out += line.substr(0, line.rfind(',')) + "\n";
    at = end == std::string::npos ? csv.size() : end + 1;
  }
  return out;
}

TEST(CriticalAngleCommand, ASweepKilledInsideARepeatContinuesItFromItsCheckpointAndEndsAsOneUninterruptedSweep) {
  testing::TempFolder tmp;
  testing::write_text(tmp.path() / "case.toml", kTinyCase);
  ASSERT_EQ(testing::sheetflow_in(tmp.path(), "critical-angle -q --no-plot case.toml -o whole").exit_code, 0);
  // A checkpoint at every chance (99 in the settling, then one after every hold); killed half-way through
  // writing the third repeat's 103rd, in its tilt.
  const std::string cmd = "cd '" + tmp.path().string() +
                          "' && SHEETFLOW_KILL_AT='atomic-write ratio0.5_gamma0.625pi_seed5.checkpoint.bin:103' '" +
                          SHEETFLOW_BINARY + "' critical-angle -q --no-plot case.toml -o parts --checkpoint-steps 1" +
                          " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFSIGNALED(status) || WEXITSTATUS(status) == 128 + 9) << "status " << status;
  const fs::path repeats = tmp.path() / "parts" / "repeats";
  ASSERT_TRUE(fs::exists(repeats / "ratio0.5_gamma0.625pi_seed5.checkpoint.bin"));
  EXPECT_FALSE(fs::exists(repeats / "ratio0.5_gamma0.625pi_seed5.csv"));
  const testing::RunResult r = testing::sheetflow_in(tmp.path(), "resume --no-plot parts");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("ratio0.5_gamma0.625pi_seed5] continuing from"), std::string::npos) << r.err;
  EXPECT_EQ(without_wall_time(testing::read_text(tmp.path() / "parts" / "critical_angle.csv")),
            without_wall_time(testing::read_text(tmp.path() / "whole" / "critical_angle.csv")));
  for (const char* f : {"ratio0.5_gamma0.625pi_seed5.holds.csv", "ratio0.5_gamma0.625pi_seed6.holds.csv"})
    EXPECT_EQ(testing::read_text(repeats / f), testing::read_text(tmp.path() / "whole" / "repeats" / f)) << f;
  EXPECT_FALSE(fs::exists(repeats / "ratio0.5_gamma0.625pi_seed5.checkpoint.bin")) << "a finished repeat keeps none";
}

TEST(CriticalAngleCommand, OverwritingADifferentCaseDropsItsRepeats) {
  testing::TempFolder tmp;
  testing::write_text(tmp.path() / "case.toml", kTinyCase);
  ASSERT_EQ(testing::sheetflow_in(tmp.path(), "critical-angle case.toml --no-plot").exit_code, 0);
  std::string other = kTinyCase;
  other.replace(other.find("seed = 5"), 8, "seed = 5\n[material]\nfriction = 0.3");
  testing::write_text(tmp.path() / "other.toml", other);
  EXPECT_NE(testing::sheetflow_in(tmp.path(), "critical-angle other.toml --no-plot").exit_code, 0);
  const testing::RunResult again = testing::sheetflow_in(tmp.path(), "critical-angle other.toml --no-plot --overwrite");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("4 repeats (2 shapes), 4 to run"), std::string::npos) << again.err;
}

TEST(CriticalAngleCommand, ACaseWithoutACriticalAngleTableIsRefused) {
  testing::TempFolder tmp;
  std::string text = kTinyCase;
  text = text.substr(0, text.find("[critical_angle]")) + "[output]\ndirectory = \"out\"\n";
  testing::write_text(tmp.path() / "case.toml", text);
  const testing::RunResult r = testing::sheetflow_in(tmp.path(), "critical-angle case.toml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no [critical_angle] table"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
}

}  // namespace
}  // namespace sheetflow
