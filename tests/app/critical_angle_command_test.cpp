// `sheetflow critical-angle` on a tiny bed: the output folder, one row per repeat, and a rerun that
// keeps the finished repeats instead of running them again.
#include <gtest/gtest.h>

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
