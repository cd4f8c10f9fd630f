// Collecting a sweep's case folders into one table.
#include "sheetflow/io/sweep_table.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "sheetflow/io/atomic_file.hpp"
#include "sheetflow/io/flat_json.hpp"

namespace sheetflow {

namespace {

namespace fs = std::filesystem;

// Values that change from machine to machine or with how the case was split by stops and resumes: wall-clock
// times and rates, and the `steps` of a run's summary.json (the steps of its last invocation only).
bool depends_on_schedule(const std::string& command, const std::string& key) {
  static const std::set<std::string> wall_clock{"wall_s", "wall_seconds", "body_steps_per_second",
                                                "ball_steps_per_second"};
  return wall_clock.count(key) > 0 || (command == "run" && key == "steps");
}

// RFC 4180 cell: quoted when it holds a comma or a quote; a line break becomes "; " (one row per line).
std::string cell(std::string text) {
  for (std::size_t at; (at = text.find('\n')) != std::string::npos;) text.replace(at, 1, "; ");
  if (text.find_first_of(",\"") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string c;
  while (std::getline(s, c, ',')) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

using Row = std::vector<std::pair<std::string, std::string>>;

// A finished case's summary rows (name, value), without the wall-clock columns.
std::vector<Row> result_rows(const fs::path& dir, const std::string& command) {
  std::vector<Row> rows;
  if (command == "critical-angle") {
    std::istringstream in(read_whole_file((dir / "critical_angle.csv").string()));
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split(line);
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      const std::vector<std::string> values = split(line);
      if (values.size() != header.size())
        throw std::runtime_error((dir / "critical_angle.csv").string() + ": a row has " +
                                 std::to_string(values.size()) + " cells for " + std::to_string(header.size()) +
                                 " columns");
      Row r;
      for (std::size_t k = 0; k < header.size(); ++k) r.emplace_back(header[k], values[k]);
      rows.push_back(std::move(r));
    }
  } else {
    const fs::path summary = dir / "summary.json";
    rows.push_back(flat_json(read_whole_file(summary.string()), summary.string()));
  }
  for (Row& r : rows) std::erase_if(r, [&](const auto& kv) { return depends_on_schedule(command, kv.first); });
  return rows;
}

}  // namespace

bool case_finished(const fs::path& dir, const std::string& command) {
  if (!fs::is_regular_file(dir / "summary.json") || fs::exists(dir / "checkpoint.bin")) return false;
  return command != "critical-angle" || fs::is_regular_file(dir / "critical_angle.csv");
}

CaseState case_state(const fs::path& dir, const std::string& command) {
  if (case_finished(dir, command)) return CaseState::done;
  const auto status = read_case_status(dir);
  if (!status) return CaseState::pending;
  // A status that says done with the outputs gone (removed by hand): run it again.
  return status->state == CaseState::done ? CaseState::pending : status->state;
}

std::string sweep_table(const fs::path& sweep_dir, const SweepPlan& plan) {
  struct Entry {
    const SweepCase* c;
    CaseState state;
    std::string error;
    std::vector<Row> results;
  };
  std::vector<Entry> entries;
  std::vector<std::string> result_columns;
  std::set<std::string> taken{"case", "status", "error"};
  taken.insert(plan.columns.begin(), plan.columns.end());
  for (const SweepCase& c : plan.cases) {
    const fs::path dir = case_folder(sweep_dir, c.name);
    Entry e{&c, CaseState::pending, {}, {}};
    try {
      e.state = case_state(dir, plan.settings.command);
      if (e.state == CaseState::done)
        e.results = result_rows(dir, plan.settings.command);
      else if (const auto s = read_case_status(dir); s && e.state == CaseState::failed)
        e.error = s->error;
    } catch (const std::exception& x) {
      e.state = CaseState::failed;
      e.error = std::string("cannot collect the case: ") + x.what();
      e.results.clear();
    }
    for (const Row& r : e.results)
      for (const auto& [name, value] : r)
        if (!taken.count(name)) {
          taken.insert(name);
          result_columns.push_back(name);
        }
    entries.push_back(std::move(e));
  }
  std::string out = "case,status";
  const auto add = [&out](const std::string& text) {
    out += ',';
    out += cell(text);
  };
  for (const auto& c : plan.columns) add(c);
  for (const auto& c : result_columns) add(c);
  out += ",error\n";
  for (const Entry& e : entries) {
    const std::vector<Row> rows = e.results.empty() ? std::vector<Row>{Row{}} : e.results;
    for (const Row& r : rows) {
      out += cell(e.c->name);
      add(state_name(e.state));
      for (const auto& v : e.c->values) add(v);
      for (const auto& name : result_columns) {
        const auto it = std::find_if(r.begin(), r.end(), [&](const auto& kv) { return kv.first == name; });
        add(it == r.end() ? std::string() : it->second);
      }
      add(e.error);
      out += '\n';
    }
  }
  return out;
}

std::vector<fs::path> finished_case_folders(const fs::path& sweep_dir, const SweepPlan& plan) {
  std::vector<fs::path> out;
  for (const SweepCase& c : plan.cases)
    if (case_finished(case_folder(sweep_dir, c.name), plan.settings.command))
      out.push_back(case_folder(sweep_dir, c.name));
  return out;
}

}  // namespace sheetflow
