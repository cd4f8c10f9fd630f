// A run that goes wrong stops on a run-time guard, and nothing is lost: the outputs up to the last sound
// output time stay (`.partial`), the failed state is written for diagnosis, and a final checkpoint of the
// last sound state is saved, from which `resume` replays the same failure exactly.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "sheetflow_binary.hpp"

namespace sheetflow {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::sheetflow_in;
using testing::TempFolder;
using testing::write_text;

// Four 1 mm spheres falling 8 mm under 20 000 g onto the floor: they hit it at ~57 m/s, and a contact
// of 8000 N/m lets them sink by ~0.75 d — far past the 0.2 d overlap guard. Outputs every 10 µs, so
// that the guard sees the impact (a contact lasts ~40 µs); no periodic checkpoint in a run this short.
std::string crashing_case() {
  std::ostringstream c;
  c << "title = \"grains fired into the floor\"\n"
    << "[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.02\n"
    << "gravity_m_per_s2 = [0.0, 0.0, -2.0e5]\n"
    << "[material]\nnormal_stiffness_N_per_m = 8000.0\n"
    << "[[grains]]\ncount = 4\nshape = \"sphere\"\ndiameter_m = 0.001\nz_min_m = 0.008\nz_max_m = 0.012\n"
    << "[time]\nduration_s = 0.002\n"
    << "[output]\ninterval_s = 1e-5\nsnapshot_interval_s = 0.0\ndirectory = \"out\"\n";
  return c.str();
}

// The guard's first line: "a contact overlaps by ... at step N (t = ... s): ...".
std::string guard_message(const std::string& err) {
  const auto at = err.find("a contact overlaps by");
  if (at == std::string::npos) return {};
  return err.substr(at, err.find('\n', at) - at);
}

TEST(GuardStop, AGrainFiredIntoTheFloorStopsTheRunWithItsOutputsAndALastSoundCheckpointKept) {
  TempFolder dir;
  write_text(dir.path() / "case.toml", crashing_case());
  const auto first = sheetflow_in(dir.path(), "run case.toml -q");
  ASSERT_EQ(first.exit_code, 1) << first.err;
  const std::string why = guard_message(first.err);
  ASSERT_FALSE(why.empty()) << first.err;
  EXPECT_NE(why.find("Raise material.normal_stiffness_N_per_m"), std::string::npos) << why;

  const fs::path out = dir.path() / "out";
  EXPECT_TRUE(fs::exists(out / "failed_state.csv"));
  EXPECT_TRUE(fs::exists(out / "checkpoint.bin")) << "the final checkpoint of the last sound state";
  EXPECT_TRUE(fs::exists(out / "timeseries.csv.partial"));
  EXPECT_FALSE(fs::exists(out / "timeseries.csv")) << "a run that failed is not marked whole";
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_NE(first.err.find("checkpoint.bin (the last state that passed the run-time guards)"), std::string::npos)
      << first.err;

  // The last row kept is the last sound output time, before the step the guard names.
  const std::string rows = read_text(out / "timeseries.csv.partial");
  std::istringstream in(rows);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  const double last_time = std::stod(last.substr(0, last.find(',')));
  const auto t_at = why.find("(t = ");
  ASSERT_NE(t_at, std::string::npos) << why;
  const double failure_time = std::stod(why.substr(t_at + 5));
  EXPECT_GT(last_time, 0.0) << "some sound outputs were written before the impact";
  EXPECT_LT(last_time, failure_time);

  // Resuming from the final checkpoint replays the very same failure: the checkpoint and the kept
  // outputs are one consistent state.
  const std::string kept_rows = rows;
  const auto again = sheetflow_in(dir.path(), "resume out -q");
  EXPECT_EQ(again.exit_code, 1) << again.err;
  EXPECT_EQ(guard_message(again.err), why) << again.err;
  EXPECT_EQ(read_text(out / "timeseries.csv.partial"), kept_rows) << "the outputs are the same after the replay";
}

// The same impact in the sheet-flow protocol: 40 spheres settling in water under 20 000 g.
std::string crashing_sheet_flow() {
  return "[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.02\ngravity_m_per_s2 = [0.0, 0.0, -2.0e5]\n"
         "[material]\nnormal_stiffness_N_per_m = 8000.0\n[fixed_layer]\nball_diameter_m = 0.001\n"
         "[[grains]]\ncount = 40\nshape = \"sphere\"\ndiameter_m = 0.001\nplacement = \"random\"\nz_min_m = 0.004\n"
         "z_max_m = 0.008\n[fluid]\nslabs = 20\n[fluid.free_stream]\nkind = \"sine\"\namplitude_m_per_s = 0.8\n"
         "period_s = 0.1\n[sheet_flow]\nsettle_s = 0.02\nperiods = 2\ndiscarded_periods = 1\nprofile_phases = 4\n"
         "[output]\ninterval_s = 1e-5\nsnapshot_interval_s = 0.0\ndirectory = \"out\"\n";
}

TEST(GuardStop, ASheetFlowRunStoppedByAGuardKeepsALastSoundCheckpointThatReplaysTheSameFailure) {
  TempFolder dir;
  write_text(dir.path() / "case.toml", crashing_sheet_flow());
  const auto first = sheetflow_in(dir.path(), "sheet-flow case.toml -q --no-plot");
  ASSERT_EQ(first.exit_code, 1) << first.err;
  const std::string why = guard_message(first.err);
  ASSERT_FALSE(why.empty()) << first.err;
  const fs::path out = dir.path() / "out";
  EXPECT_TRUE(fs::exists(out / "failed_state.csv"));
  EXPECT_TRUE(fs::exists(out / "checkpoint.bin"));
  EXPECT_TRUE(fs::exists(out / "flux.csv.partial"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const std::string kept = read_text(out / "flux.csv.partial");
  const auto again = sheetflow_in(dir.path(), "resume out -q --no-plot");
  EXPECT_EQ(again.exit_code, 1) << again.err;
  EXPECT_EQ(guard_message(again.err), why) << again.err;
  EXPECT_EQ(read_text(out / "flux.csv.partial"), kept);
}

}  // namespace
}  // namespace sheetflow
