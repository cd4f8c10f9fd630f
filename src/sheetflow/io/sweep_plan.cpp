// The sweep plan in TOML: settings, columns, and one [[cases]] entry (name, values) per case.
#include "sheetflow/io/sweep_plan.hpp"

#include <toml++/toml.h>

#include <sstream>
#include <stdexcept>

#include "sheetflow/io/atomic_file.hpp"

namespace sheetflow {

namespace fs = std::filesystem;

fs::path case_folder(const fs::path& sweep_dir, const std::string& name) {
  return sweep_dir / "cases" / name;
}

std::string sweep_plan_toml(const SweepPlan& p) {
  toml::array columns, cases;
  for (const auto& c : p.columns) columns.push_back(c);
  for (const auto& c : p.cases) {
    toml::array values;
    for (const auto& v : c.values) values.push_back(v);
    cases.push_back(toml::table{{"name", c.name}, {"values", values}});
  }
  const SweepSettings& s = p.settings;
  const toml::table t{{"command", s.command},
                      {"workers", static_cast<std::int64_t>(s.workers)},
                      {"threads", s.threads},
                      {"checkpoint_minutes", s.checkpoint_minutes},
                      {"checkpoint_steps", static_cast<std::int64_t>(s.checkpoint_steps)},
                      {"columns", columns},
                      {"cases", cases}};
  std::ostringstream o;
  o << "# The cases of this sweep (sheetflow " SHEETFLOW_VERSION
       "): `sheetflow sweep` on this folder reruns or collects them.\n"
    << t << "\n";
  return o.str();
}

SweepPlan parse_sweep_plan(const std::string& text, const std::string& source) {
  toml::table t;
  try {
    t = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(source + ": unreadable (" + std::string(e.description()) + ")");
  }
  const auto bad = [&](const std::string& what) { return std::runtime_error(source + ": " + what + " (damaged?)"); };
  SweepPlan p;
  SweepSettings& s = p.settings;
  s.command = t["command"].value_or(std::string{});
  if (s.command != "run" && s.command != "sheet-flow" && s.command != "critical-angle")
    throw bad("`command` must be run, sheet-flow or critical-angle");
  const std::int64_t workers = t["workers"].value_or(std::int64_t{1}), threads = t["threads"].value_or(std::int64_t{1});
  if (workers < 1 || workers > 1024) throw bad("`workers` must be between 1 and 1024");
  if (threads < 1 || threads > 1024) throw bad("`threads` must be between 1 and 1024");
  s.workers = static_cast<unsigned>(workers);
  s.threads = static_cast<int>(threads);
  s.checkpoint_minutes = t["checkpoint_minutes"].value_or(10.0);
  s.checkpoint_steps = static_cast<std::uint64_t>(t["checkpoint_steps"].value_or(std::int64_t{0}));
  const toml::array* columns = t["columns"].as_array();
  const toml::array* cases = t["cases"].as_array();
  if (!columns || !cases) throw bad("`columns` and `cases` are missing");
  for (const auto& c : *columns) p.columns.push_back(c.value_or(std::string{}));
  for (const auto& node : *cases) {
    const toml::table* c = node.as_table();
    const toml::array* values = c ? (*c)["values"].as_array() : nullptr;
    if (!values || values->size() != p.columns.size()) throw bad("a case has no name or the wrong number of values");
    SweepCase sc;
    sc.name = (*c)["name"].value_or(std::string{});
    if (sc.name.empty()) throw bad("a case has no name");
    for (const auto& v : *values) sc.values.push_back(v.value_or(std::string{}));
    p.cases.push_back(std::move(sc));
  }
  return p;
}

void write_sweep_plan(const fs::path& sweep_dir, const SweepPlan& plan) {
  write_file_atomically((sweep_dir / "sweep.resolved.toml").string(), sweep_plan_toml(plan));
}

SweepPlan read_sweep_plan(const fs::path& sweep_dir) {
  const fs::path file = sweep_dir / "sweep.resolved.toml";
  if (!fs::is_regular_file(file))
    throw std::runtime_error(file.string() + " is missing: " + sweep_dir.string() +
                             " is not a sweep folder (give the sweep file, or the folder a sweep wrote)");
  return parse_sweep_plan(read_whole_file(file.string()), file.string());
}

}  // namespace sheetflow
