// The run record, in TOML.
#include "sheetflow/io/run_record.hpp"

#include <toml++/toml.h>

#include <sstream>
#include <stdexcept>

#include "sheetflow/io/atomic_file.hpp"

namespace sheetflow {

void write_run_record(const std::filesystem::path& dir, const RunRecord& r) {
  toml::table t{{"command", r.command},
                {"threads", r.threads},
                {"jobs", static_cast<std::int64_t>(r.jobs)},
                {"checkpoint_minutes", r.checkpoint_minutes},
                {"checkpoint_steps", static_cast<std::int64_t>(r.checkpoint_steps)},
                {"no_plot", r.no_plot}};
  std::ostringstream text;
  text << "# How this run was started (sheetflow " SHEETFLOW_VERSION "); `sheetflow resume` reads it.\n" << t << "\n";
  write_file_atomically((dir / "run.toml").string(), text.str());
}

RunRecord read_run_record(const std::filesystem::path& dir) {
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
  RunRecord r;
  const auto command = t["command"].value<std::string>();
  if (!command || (*command != "run" && *command != "sheet-flow" && *command != "critical-angle"))
    throw std::runtime_error(file.string() + ": `command` must be run, sheet-flow or critical-angle");
  r.command = *command;
  r.threads = static_cast<int>(t["threads"].value_or(std::int64_t{1}));
  r.jobs = static_cast<unsigned>(t["jobs"].value_or(std::int64_t{1}));
  r.checkpoint_minutes = t["checkpoint_minutes"].value_or(10.0);
  r.checkpoint_steps = static_cast<std::uint64_t>(t["checkpoint_steps"].value_or(std::int64_t{0}));
  r.no_plot = t["no_plot"].value_or(false);
  return r;
}

}  // namespace sheetflow
