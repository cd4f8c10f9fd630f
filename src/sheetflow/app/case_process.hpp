// One case of a sweep run as a child process, `sheetflow COMMAND case.toml -o .` in the case's folder, with
// its stdout and stderr appended to stdout.log and stderr.log there: a crash, a guard stop or a kill of one
// case cannot take the sweep down, and each case continues from its own checkpoint when started again.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sheetflow/io/case_status.hpp"
#include "sheetflow/io/sweep_file.hpp"

namespace sheetflow::app {

struct CaseProcess {
  pid_t pid = -1;
  std::size_t index = 0;  // in the sweep plan
  std::filesystem::path dir;
  CaseStatus status;               // as recorded when it started
  std::uintmax_t stderr_from = 0;  // where this attempt's part of stderr.log begins
  std::chrono::steady_clock::time_point started;
};

// The arguments after `sheetflow` that run a case in its folder with the sweep's settings.
std::vector<std::string> case_arguments(const SweepSettings& s);

// Records the attempt in status.toml (running, attempts + 1) and starts the child. The child gets SIGTERM
// when the sweep process that started it dies, so it checkpoints and stops instead of running on unseen; and
// it first waits for the case folder's lock (.lock), which a child of an earlier, killed sweep may still hold.
CaseProcess start_case(const std::filesystem::path& dir, std::size_t index, const std::vector<std::string>& args,
                       int rank, const std::string& host);

// The case's status once its child ended with `wait_status` (from waitpid), also written to status.toml:
// done (exit 0 with the final outputs), interrupted (stopped by SIGINT or SIGTERM: it checkpointed), or failed,
// with the error the case printed (or how it died).
CaseStatus finish_case(const CaseProcess& p, int wait_status, const std::string& command);

}  // namespace sheetflow::app
