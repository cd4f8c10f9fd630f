// docs/ERRORS.md rows that need the `sheetflow` program: how a refusal is printed, the command-line parser's
// own refusal, the run folder, and checkpoints that cannot be continued, each with its whole message.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "sheetflow_binary.hpp"

namespace sheetflow {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::RunResult;
using testing::sheetflow_in;
using testing::TempFolder;
using testing::write_text;

// Forty 1 mm spheres dropped onto a rough base; a frame every 2 ms, so a run stopped at 10 ms has frames.
std::string drop_case(int count = 40, int seed = 1) {
  return "seed = " + std::to_string(seed) +
         "\n[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.02\n"
         "[fixed_layer]\nball_diameter_m = 0.001\n"
         "[[grains]]\ncount = " +
         std::to_string(count) +
         "\nshape = \"sphere\"\ndiameter_m = 0.001\nplacement = \"random\"\nz_min_m = 0.0012\nz_max_m = 0.008\n"
         "[time]\nduration_s = 0.02\n[output]\ninterval_s = 0.002\nsnapshot_interval_s = 0.002\n";
}

TEST(ErrorCatalogue, ARefusedCaseIsPrintedAsSheetflowErrorOnStderrWithExitStatusOne) {
  TempFolder tmp;
  write_text(tmp.path() / "bad.toml", "[[grains]]\ncount = 20\ndiameter_m = 0.001\n[material]\nfrction = 0.4\n");
  const RunResult r = sheetflow_in(tmp.path(), "run -q -o out bad.toml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            "sheetflow: error: bad.toml:5: `material.frction`: unknown key; did you mean `material.friction`?\n");
  EXPECT_FALSE(fs::exists(tmp.path() / "out")) << "a refused case leaves no run folder";
}

TEST(ErrorCatalogue, AMissingCaseFileIsRefusedByTheCommandLineParser) {
  TempFolder tmp;
  const RunResult r = sheetflow_in(tmp.path(), "run -q absent.toml");
  EXPECT_EQ(r.exit_code, 105);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "case: File does not exist: absent.toml\nRun with --help for more information.\n");
}

TEST(ErrorCatalogue, AnExperimentCommandOnACaseWithoutItsTableIsRefusedPointingToAnExample) {
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", drop_case(3));
  RunResult r = sheetflow_in(tmp.path(), "sheet-flow -q --no-plot case.toml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "sheetflow: error: case.toml: no [sheet_flow] table; this command needs one (see examples/king1991/)\n");
  r = sheetflow_in(tmp.path(), "critical-angle -q case.toml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "sheetflow: error: case.toml: no [critical_angle] table; this command needs one (see "
            "examples/critical_angle/)\n");
}

TEST(ErrorCatalogue, AnOutputFolderThatCannotBeCreatedOrHoldsAnotherCaseIsRefused) {
  TempFolder tmp;
  write_text(tmp.path() / "a.toml", drop_case(3, 1));
  write_text(tmp.path() / "b.toml", drop_case(3, 2));
  write_text(tmp.path() / "afile", "x");
  RunResult r = sheetflow_in(tmp.path(), "run -q -o afile/x a.toml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "sheetflow: error: output folder afile/x cannot be created: Not a directory\n");
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q -o o a.toml --stop-at-s 0.001").exit_code, 0);
  r = sheetflow_in(tmp.path(), "run -q -o o b.toml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "sheetflow: error: output folder o already holds a run of a different case; choose another folder with "
            "--output, or pass --overwrite to replace it\n");
}

// `out` restored from `pristine`, as it was when the run stopped.
void restore(const fs::path& tmp) {
  fs::remove_all(tmp / "out");
  fs::copy(tmp / "pristine", tmp / "out", fs::copy_options::recursive);
}

std::string resume_error(const fs::path& tmp) {
  const RunResult r = sheetflow_in(tmp, "resume -q out");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  return r.err;
}

TEST(ErrorCatalogue, ACheckpointThatIsDamagedForeignOrMissingItsOutputsIsRefusedNamingTheFile) {
  TempFolder tmp;
  const fs::path dir = tmp.path();
  write_text(dir / "case.toml", drop_case(40));
  write_text(dir / "other.toml", drop_case(30));
  ASSERT_EQ(sheetflow_in(dir, "run -q case.toml -o out --stop-at-s 0.01").exit_code, 0);
  ASSERT_EQ(sheetflow_in(dir, "run -q other.toml -o other --stop-at-s 0.01").exit_code, 0);
  // A copy to restore from: the run's resolved case names `out`, so only `out` can continue it.
  fs::copy(dir / "out", dir / "pristine", fs::copy_options::recursive);
  const std::string good = read_text(dir / "pristine" / "checkpoint.bin");
  const std::string error = "sheetflow: error: ";

  restore(dir);
  std::string bytes = good;
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  write_text(dir / "out" / "checkpoint.bin", bytes);
  EXPECT_EQ(resume_error(dir), error +
                                   "out/checkpoint.bin: damaged (its length or checksum does not match what it "
                                   "records); remove it to start the run again, or run with --overwrite\n");
  write_text(dir / "out" / "checkpoint.bin", good.substr(0, good.size() - 100));
  EXPECT_EQ(resume_error(dir), error +
                                   "out/checkpoint.bin: damaged (its length or checksum does not match what it "
                                   "records); remove it to start the run again, or run with --overwrite\n");

  const std::string version = SHEETFLOW_VERSION;
  ASSERT_EQ(version.size(), 5u) << "the test replaces the version by one of the same length";
  bytes = good;
  bytes.replace(bytes.find(version), version.size(), "0.0.9");
  write_text(dir / "out" / "checkpoint.bin", bytes);
  EXPECT_EQ(resume_error(dir), error +
                                   "out/checkpoint.bin: written by sheetflow 0.0.9 (checkpoint format 3); this is "
                                   "sheetflow " +
                                   version +
                                   " (format 3). Continue it with the program that wrote "
                                   "it, or start the run again with --overwrite\n");

  std::string format_1(8, '\0');  // the length of the magic string, little-endian, then the string
  format_1[0] = 22;
  write_text(dir / "out" / "checkpoint.bin", format_1 + "sheetflow-checkpoint-1");
  EXPECT_EQ(resume_error(dir), error +
                                   "out/checkpoint.bin: a checkpoint of an earlier sheetflow (format 1); this is "
                                   "sheetflow " +
                                   version +
                                   " (format 3). Continue it with the program that wrote "
                                   "it, or start the run again with --overwrite\n");

  write_text(dir / "out" / "checkpoint.bin", "not a checkpoint at all, just some text\n");
  EXPECT_EQ(resume_error(dir), error + "out/checkpoint.bin: not a sheetflow checkpoint (damaged or another file)\n");

  fs::copy_file(dir / "other" / "checkpoint.bin", dir / "out" / "checkpoint.bin", fs::copy_options::overwrite_existing);
  EXPECT_EQ(resume_error(dir), error +
                                   "out/checkpoint.bin: holds 66 entries where the case has 76 (a checkpoint of "
                                   "another case?); remove it or run with --overwrite\n");

  restore(dir);
  fs::remove(dir / "out" / "timeseries.csv.partial");
  EXPECT_EQ(resume_error(dir), error +
                                   "cannot continue out/timeseries.csv.partial: No such file or directory (the "
                                   "checkpoint's output was removed; rerun with --overwrite)\n");
  restore(dir);
  write_text(dir / "out" / "timeseries.csv.partial", "time_s\n");
  EXPECT_EQ(resume_error(dir), error +
                                   "cannot continue out/timeseries.csv.partial: it is shorter than at the "
                                   "checkpoint; rerun with --overwrite\n");

  restore(dir);
  fs::remove(dir / "out" / "snapshots.h5.partial");
  EXPECT_EQ(resume_error(dir), error +
                                   "out/snapshots.h5.partial is missing: the checkpoint needs its first 7 frames; "
                                   "start the run again with --overwrite, or continue without them: sheetflow "
                                   "resume RUN_DIR --restart-snapshots\n");
  restore(dir);
  write_text(dir / "out" / "snapshots.h5.partial", "not HDF5\n");
  EXPECT_EQ(resume_error(dir), error +
                                   "out/snapshots.h5.partial cannot be opened as HDF5 (damaged?); start the run "
                                   "again with --overwrite\n");

  restore(dir);
  const RunResult r = sheetflow_in(dir, "resume -q out");
  EXPECT_EQ(r.exit_code, 0) << "the untouched run continues: " << r.err;
}

TEST(ErrorCatalogue, ResumingAFolderThatIsNotARunOrIsFinishedSaysSo) {
  TempFolder tmp;
  fs::create_directories(tmp.path() / "empty");
  RunResult r = sheetflow_in(tmp.path(), "resume empty");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "sheetflow: error: empty/run.toml is missing: empty is not a run folder made by this version of "
            "sheetflow\n");
  write_text(tmp.path() / "case.toml", drop_case(3));
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml -o done").exit_code, 0);
  r = sheetflow_in(tmp.path(), "resume -q done");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "done: the run is finished (summary.json, no checkpoint); nothing to resume\n");
}

}  // namespace
}  // namespace sheetflow
