// Checkpoint options and the run record.
#include "sheetflow/app/run_options.hpp"

#include "sheetflow/io/run_record.hpp"

namespace sheetflow::app {

void add_checkpoint_options(CLI::App* sub, RunOptions& o) {
  sub->add_option("--checkpoint-minutes", o.checkpoint_minutes,
                  "Wall-clock minutes between checkpoints (checkpoint.bin; `sheetflow resume DIR` continues from it); "
                  "0: not by time")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--checkpoint-steps", o.checkpoint_steps,
                  "Time steps between checkpoints (at the next output time); 0: not by steps")
      ->capture_default_str();
  sub->add_option("--stop-at-s", o.stop_at_s,
                  "Stop after this much simulated time (s, from the run's start) with a checkpoint; resume to continue")
      ->check(CLI::PositiveNumber);
}

void write_run_record(const std::filesystem::path& dir, const RunOptions& o) {
  sheetflow::write_run_record(dir, RunRecord{o.command, o.threads, o.jobs, o.checkpoint_minutes, o.checkpoint_steps,
                                             o.no_plot});
}

RunOptions read_run_record(const std::filesystem::path& dir) {
  const RunRecord r = sheetflow::read_run_record(dir);
  RunOptions o;
  o.command = r.command;
  o.threads = r.threads;
  o.jobs = r.jobs;
  o.checkpoint_minutes = r.checkpoint_minutes;
  o.checkpoint_steps = r.checkpoint_steps;
  o.no_plot = r.no_plot;
  return o;
}

}  // namespace sheetflow::app
