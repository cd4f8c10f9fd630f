// What a run command was asked, shared by `run`, `sheet-flow` and `critical-angle`, and kept in the run
// folder (run.toml) so that `sheetflow resume RUN_DIR` continues it with the same settings.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

namespace sheetflow::app {

struct RunOptions {
  std::string command;            // "run", "sheet-flow" or "critical-angle"
  std::string case_file, output;  // output: overrides output.directory
  bool overwrite = false, quiet = false, no_plot = false;
  int threads = 1;                // OpenMP threads of the step (0: every core)
  unsigned jobs = 1;              // critical-angle: repeats run side by side
  double checkpoint_minutes = 10.0;   // wall-clock minutes between checkpoints (0: not by time)
  std::uint64_t checkpoint_steps = 0; // steps between checkpoints (0: not by steps)
  double stop_at_s = 0.0;         // stop (with a checkpoint) after this much simulated time; 0: run to the end
  bool resuming = false;          // set by `resume`: continue from the folder's checkpoint
  bool restart_snapshots = false; // `resume --restart-snapshots`: a new snapshot file from the checkpoint on
};

// --checkpoint-minutes and --checkpoint-steps, and --stop-at-s.
void add_checkpoint_options(CLI::App* sub, RunOptions& o);

// RUN_DIR/run.toml: the command and the options that change how a run continues (threads: bit-for-bit
// continuation needs the same count). Written atomically when a run starts.
void write_run_record(const std::filesystem::path& dir, const RunOptions& o);
// Throws std::runtime_error naming the file if it is missing or unreadable.
RunOptions read_run_record(const std::filesystem::path& dir);

}  // namespace sheetflow::app
