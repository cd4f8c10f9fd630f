// The run folder refuses, naming it, a folder it cannot write and one holding another case's run.
#include "sheetflow/app/run_folder.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "../io/temp_folder.hpp"

namespace sheetflow::app {
namespace {

namespace fs = std::filesystem;

std::string refusal(const std::string& dir, const std::string& resolved, bool overwrite = false) {
  try {
    prepare_run_folder(dir, resolved, overwrite);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(RunFolder, AFolderWhereTheResolvedCaseCannotBeWrittenIsRefusedNamingIt) {
  testing::TempFolder tmp;
  const std::string dir = (tmp.path() / "out").string();
  // The temporary file of the atomic write is taken by a (non-empty) folder: the write itself fails, as
  // it would in a read-only folder (which root, running CI, could still write).
  const fs::path blocker = fs::path(dir) / ("case.resolved.toml.tmp." + std::to_string(::getpid()));
  fs::create_directories(blocker);
  testing::write_text(blocker / "keep", "x");
  const std::string m = refusal(dir, "title = \"a\"\n");
  EXPECT_EQ(m.rfind("output folder " + dir + " is not writable: cannot write " + blocker.string() + ": ", 0), 0u) << m;
}

TEST(RunFolder, AReadOnlyFolderIsRefusedNamingItUnlessRunAsRoot) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders; the test above covers the message";
  testing::TempFolder tmp;
  const fs::path dir = tmp.path() / "out";
  fs::create_directories(dir);
  ::chmod(dir.c_str(), 0555);
  const std::string m = refusal(dir.string(), "title = \"a\"\n");
  ::chmod(dir.c_str(), 0755);
  EXPECT_NE(m.find("is not writable"), std::string::npos) << m;
  EXPECT_NE(m.find("Permission denied"), std::string::npos) << m;
}

TEST(RunFolder, AFolderPathThroughAFileIsRefusedAsNotCreatable) {
  testing::TempFolder tmp;
  testing::write_text(tmp.path() / "afile", "x");
  const std::string dir = (tmp.path() / "afile" / "x").string();
  EXPECT_EQ(refusal(dir, "title = \"a\"\n"), "output folder " + dir + " cannot be created: Not a directory");
}

TEST(RunFolder, AFolderHoldingAnotherCaseIsRefusedUnlessOverwritten) {
  testing::TempFolder tmp;
  const std::string dir = (tmp.path() / "out").string();
  ASSERT_EQ(refusal(dir, "title = \"a\"\n"), "");
  EXPECT_EQ(refusal(dir, "title = \"b\"\n"),
            "output folder " + dir +
                " already holds a run of a different case; choose another folder with --output, or pass --overwrite "
                "to replace it");
  EXPECT_EQ(refusal(dir, "title = \"b\"\n", true), "");
}

TEST(RunFolder, AFolderMovedElsewhereStillHoldsTheSameCase) {
  testing::TempFolder tmp;
  const std::string dir = (tmp.path() / "moved").string();
  // Written where it was first run; the resolved case names that folder.
  ASSERT_EQ(refusal(dir, "title = \"a\"\n[output]\ndirectory = \"runs/first\"\n"), "");
  EXPECT_EQ(refusal(dir, "title = \"a\"\n[output]\ndirectory = \"moved\"\n"), "")
      << "only output.directory differs: the same case";
}

}  // namespace
}  // namespace sheetflow::app
