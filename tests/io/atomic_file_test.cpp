// Atomic whole-file replacement: the new content replaces the old, and no temporary file is left behind.
#include "sheetflow/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "temp_folder.hpp"

namespace sheetflow {
namespace {

using testing::read_text;
using testing::TempFolder;

std::size_t files_in(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, WritesTheContentAndLeavesNoTemporaryFile) {
  TempFolder tmp;
  write_file_atomically(tmp.file("a.txt"), "first\n");
  EXPECT_EQ(read_text(tmp.path() / "a.txt"), "first\n");
  EXPECT_EQ(files_in(tmp.path()), 1u);
}

TEST(AtomicFile, ReplacesLongerContentCompletely) {
  TempFolder tmp;
  write_file_atomically(tmp.file("a.txt"), std::string(100000, 'x'));
  write_file_atomically(tmp.file("a.txt"), "short");
  EXPECT_EQ(read_text(tmp.path() / "a.txt"), "short");
  write_file_atomically(tmp.file("a.txt"), "");
  EXPECT_EQ(read_text(tmp.path() / "a.txt"), "");
  EXPECT_EQ(files_in(tmp.path()), 1u);
}

TEST(AtomicFile, UnwritableFolderIsRefusedNamingThePathAndLeavesNothing) {
  TempFolder tmp;
  const std::string path = tmp.file("missing-folder/a.txt");
  try {
    write_file_atomically(path, "x");
    FAIL() << "wrote into a folder that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_EQ(files_in(tmp.path()), 0u);
}

TEST(AtomicFile, ReplacingADirectoryFailsAndLeavesNoTemporaryFile) {
  TempFolder tmp;
  std::filesystem::create_directory(tmp.path() / "taken");
  EXPECT_THROW(write_file_atomically(tmp.file("taken"), "x"), std::runtime_error);
  EXPECT_EQ(files_in(tmp.path()), 1u);
  EXPECT_TRUE(std::filesystem::is_directory(tmp.path() / "taken"));
}

}  // namespace
}  // namespace sheetflow
