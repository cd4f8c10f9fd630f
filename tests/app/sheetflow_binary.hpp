// Runs the built `sheetflow` executable in a folder, keeping its exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "../io/temp_folder.hpp"

namespace sheetflow::testing {

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

// Runs a shell command with `dir` as working directory, keeping its exit code, stdout and stderr.
inline RunResult shell_in(const std::filesystem::path& dir, const std::string& command) {
  const std::filesystem::path out = dir / ".stdout.txt", err = dir / ".stderr.txt";
  std::string full = "cd '";
  full += dir.string();
  full += "' && " + command + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(full.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// Runs `sheetflow ARGS` with `dir` as working directory.
inline RunResult sheetflow_in(const std::filesystem::path& dir, const std::string& args) {
  std::string command = "'";  // appended piece by piece: GCC 12 misreports "literal" + std::string as -Wrestrict
  command += SHEETFLOW_BINARY;
  command += "' ";
  command += args;
  return shell_in(dir, command);
}

}  // namespace sheetflow::testing
