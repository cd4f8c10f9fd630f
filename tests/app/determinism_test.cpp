// The same case run twice with the same thread count gives identical files: outputs depend on the case
// alone, not on the run (addresses, timing, what else the machine does).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "run_files.hpp"
#include "sheetflow_binary.hpp"

namespace sheetflow {
namespace {

namespace fs = std::filesystem;

// Thirty beach-sand grains dropped into water under a fast wave: contacts, rotation, fluid coupling.
const char* kCase = R"(
[domain]
length_x_m = 0.006
length_y_m = 0.006
height_m = 0.02
[fixed_layer]
ball_diameter_m = 0.001
[[grains]]
count = 30
shape = "composite"
r2_over_r1 = 0.5
gamma2 = "0.625pi"
diameter_m = 0.001
placement = "random"
z_min_m = 0.0012
z_max_m = 0.006
[fluid]
slabs = 20
[fluid.free_stream]
kind = "sine"
amplitude_m_per_s = 0.8
period_s = 0.1
[time]
duration_s = 0.08
[output]
interval_s = 0.002
snapshot_interval_s = 0.01
)";

TEST(Determinism, OneCaseRunTwiceWritesIdenticalFiles) {
  testing::TempFolder tmp;
  testing::write_text(tmp.path() / "case.toml", kCase);
  for (const char* dir : {"first", "second"}) {
    const testing::RunResult r = testing::sheetflow_in(tmp.path(), std::string("run -q case.toml -o ") + dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  testing::expect_same_results(tmp.path() / "first", tmp.path() / "second",
                               {"timeseries.csv", "final_state.csv", "fluid_profiles.csv", "fluid_series.csv"});
}

TEST(Determinism, OneCaseRunTwiceOnTwoThreadsWritesIdenticalFiles) {
  testing::TempFolder tmp;
  testing::write_text(tmp.path() / "case.toml", kCase);
  for (const char* dir : {"first", "second"}) {
    const testing::RunResult r =
        testing::sheetflow_in(tmp.path(), std::string("run -q --threads 2 case.toml -o ") + dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  testing::expect_same_results(tmp.path() / "first", tmp.path() / "second",
                               {"timeseries.csv", "final_state.csv", "fluid_profiles.csv", "fluid_series.csv"});
}

// More than one thread and no OMP_WAIT_POLICY: the program runs itself again with spinning threads (faster on
// idle cores); how threads wait changes nothing in the results.
TEST(Determinism, TwoThreadsThatSpinWhileTheyWaitWriteTheFilesOfTwoThreadsThatSleep) {
  testing::TempFolder tmp;
  // 3 ms (2 000 steps): spinning threads that share their cores with other tests wait long at each barrier.
  std::string text = kCase;
  text.replace(text.find("duration_s = 0.08"), std::string("duration_s = 0.08").size(), "duration_s = 0.003");
  testing::write_text(tmp.path() / "case.toml", text);
  std::string run = "'";  // piece by piece: GCC 12 misreports "literal" + std::string as -Wrestrict
  run += SHEETFLOW_BINARY;
  run += "' run --threads 2 case.toml -o ";
  const testing::RunResult spinning = testing::shell_in(tmp.path(), "env -u OMP_WAIT_POLICY " + run + "spinning");
  ASSERT_EQ(spinning.exit_code, 0) << spinning.err;
  EXPECT_NE(spinning.err.find("; 2 threads (OMP_WAIT_POLICY=active)"), std::string::npos) << spinning.err;
  const testing::RunResult sleeping = testing::shell_in(tmp.path(), "OMP_WAIT_POLICY=passive " + run + "sleeping");
  ASSERT_EQ(sleeping.exit_code, 0) << sleeping.err;
  EXPECT_NE(sleeping.err.find("; 2 threads (OMP_WAIT_POLICY=passive)"), std::string::npos) << sleeping.err;
  testing::expect_same_results(tmp.path() / "spinning", tmp.path() / "sleeping",
                               {"timeseries.csv", "final_state.csv", "fluid_profiles.csv", "fluid_series.csv"});
}

}  // namespace
}  // namespace sheetflow
