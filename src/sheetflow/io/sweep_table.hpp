// SWEEP_DIR/sweep.csv, rebuilt from the case folders: each case's parameters, state and summary values.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sheetflow/io/case_status.hpp"
#include "sheetflow/io/sweep_plan.hpp"

namespace sheetflow {

// Whether the case's command finished: its final outputs are in the folder (summary.json is written last,
// and no checkpoint.bin is left; a critical-angle case also has its critical_angle.csv).
bool case_finished(const std::filesystem::path& case_dir, const std::string& command);

// The state the folder shows: done when finished (whatever the status file says: a sweep killed after the
// case ended but before it recorded so), else the status file's state, pending without one.
CaseState case_state(const std::filesystem::path& case_dir, const std::string& command);

// sweep.csv: columns `case`, `status`, the plan's parameter columns, the summary values (critical-angle: the
// critical_angle.csv rows, one row per repeat; run and sheet-flow: summary.json, nested keys joined by `_`),
// then `error`. Values that depend on the machine or the schedule (wall-clock times and rates) are left out, so
// the same sweep gives the same bytes on one worker, on many, or under MPI. Rows in the plan's order.
std::string sweep_table(const std::filesystem::path& sweep_dir, const SweepPlan& plan);

// The folders of the plan's finished cases, in the plan's order (for `sheetflow report` and `plot`).
std::vector<std::filesystem::path> finished_case_folders(const std::filesystem::path& sweep_dir, const SweepPlan& plan);

}  // namespace sheetflow
