// RUN_DIR/run.toml: how a run was started (command, threads, checkpoint settings), so that `resume` can
// continue it the same way. Written atomically when a run starts.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace sheetflow {

struct RunRecord {
  std::string command;  // "run", "sheet-flow" or "critical-angle"
  int threads = 1;
  unsigned jobs = 1;
  double checkpoint_minutes = 10.0;
  std::uint64_t checkpoint_steps = 0;
  bool no_plot = false;
};

void write_run_record(const std::filesystem::path& dir, const RunRecord& r);
// Throws std::runtime_error naming the file if it is missing, unreadable or names no known command.
RunRecord read_run_record(const std::filesystem::path& dir);

}  // namespace sheetflow
