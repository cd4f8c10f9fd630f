// The expanded sweep: every case's name, parameter values and resolved case, and how they are run. Kept in
// the sweep folder (SWEEP_DIR/sweep.resolved.toml) so that a rerun, `--collect` and every MPI rank work from
// the same list, without the sweep file or its base cases.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sheetflow/io/sweep_file.hpp"

namespace sheetflow {

struct SweepCase {
  std::string name;                 // stable and readable, e.g. "friction0.5_seed3"; its folder is cases/NAME/
  std::vector<std::string> values;  // one per SweepPlan::columns, as text
  std::string case_toml;            // the resolved case (empty when read back from a sweep folder)
};

struct SweepPlan {
  SweepSettings settings;
  std::vector<std::string> columns;  // parameter columns of sweep.csv: dotted keys, labels, `seed`
  std::vector<SweepCase> cases;      // in the order of the product (first [[vary]] outermost, seeds innermost)
};

// SWEEP_DIR/cases/NAME
std::filesystem::path case_folder(const std::filesystem::path& sweep_dir, const std::string& name);

// The plan as TOML text, and back (case_toml left empty). Throws std::runtime_error naming `source`.
std::string sweep_plan_toml(const SweepPlan& plan);
SweepPlan parse_sweep_plan(const std::string& text, const std::string& source);

// SWEEP_DIR/sweep.resolved.toml, written atomically; read_sweep_plan throws naming the file when it is
// missing ("not a sweep folder") or unreadable.
void write_sweep_plan(const std::filesystem::path& sweep_dir, const SweepPlan& plan);
SweepPlan read_sweep_plan(const std::filesystem::path& sweep_dir);

}  // namespace sheetflow
