// Checkpoint options and the run record.
#include "sheetflow/app/run_options.hpp"

#include <toml++/toml.h>

#include <sstream>
#include <stdexcept>

#include "sheetflow/io/atomic_file.hpp"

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
  toml::table t{{"command", o.command},
                {"threads", o.threads},
                {"jobs", static_cast<std::int64_t>(o.jobs)},
                {"checkpoint_minutes", o.checkpoint_minutes},
                {"checkpoint_steps", static_cast<std::int64_t>(o.checkpoint_steps)},
                {"no_plot", o.no_plot}};
  std::ostringstream text;
  text << "# How this run was started (sheetflow " SHEETFLOW_VERSION "); `sheetflow resume` reads it.\n" << t << "\n";
  write_file_atomically((dir / "run.toml").string(), text.str());
}

RunOptions read_run_record(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "run.toml";
  if (!std::filesystem::exists(file))
    throw std::runtime_error(file.string() + " is missing: " + dir.string() +
                             " is not a run folder made by this version of sheetflow");
  toml::table t;
  try {
    t = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(file.string() + ": unreadable (" + std::string(e.description()) + ")");
  }
  RunOptions o;
  const auto command = t["command"].value<std::string>();
  if (!command || (*command != "run" && *command != "sheet-flow" && *command != "critical-angle"))
    throw std::runtime_error(file.string() + ": `command` must be run, sheet-flow or critical-angle");
  o.command = *command;
  o.threads = static_cast<int>(t["threads"].value_or(std::int64_t{1}));
  o.jobs = static_cast<unsigned>(t["jobs"].value_or(std::int64_t{1}));
  o.checkpoint_minutes = t["checkpoint_minutes"].value_or(10.0);
  o.checkpoint_steps = static_cast<std::uint64_t>(t["checkpoint_steps"].value_or(std::int64_t{0}));
  o.no_plot = t["no_plot"].value_or(false);
  return o;
}

}  // namespace sheetflow::app
