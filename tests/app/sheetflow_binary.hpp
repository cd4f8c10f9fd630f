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

// Runs `sheetflow ARGS` with `dir` as working directory.
inline RunResult sheetflow_in(const std::filesystem::path& dir, const std::string& args) {
  const std::filesystem::path out = dir / ".stdout.txt", err = dir / ".stderr.txt";
  const std::string command = "cd '" + dir.string() + "' && '" + SHEETFLOW_BINARY + "' " + args + " >'" + out.string() +
                              "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

}  // namespace sheetflow::testing
