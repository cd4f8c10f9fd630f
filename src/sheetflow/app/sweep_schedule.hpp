// The schedule of a sweep: rank 0 hands out the cases to run one at a time to whichever worker slot is free,
// its own and those of every other rank (self-scheduling: a rank with quick cases takes more of them); each
// rank runs its cases as child processes (app/case_process) and reports how each ended.
#pragma once

#include <filesystem>
#include <functional>
#include <vector>

#include "sheetflow/app/mpi_ranks.hpp"
#include "sheetflow/io/case_status.hpp"
#include "sheetflow/io/sweep_plan.hpp"

namespace sheetflow::app {

struct ScheduleOutcome {
  std::size_t done = 0, failed = 0, interrupted = 0;  // of the cases run now, as rank 0 heard
  int stop_signal = 0;                                // SIGINT or SIGTERM that stopped this rank, 0 if none
};

// Runs the cases `todo` (indices into plan.cases; rank 0's list, ignored on the other ranks) with
// plan.settings.workers slots on every rank. SIGINT or SIGTERM stops the hand-out and passes the signal to the
// running cases, which checkpoint and stop (interrupted); a rerun continues them. `on_end` is called on rank 0
// after each case ends, with its index and state.
ScheduleOutcome run_schedule(const SweepPlan& plan, const std::filesystem::path& sweep_dir,
                             const std::vector<std::size_t>& todo, const Ranks& ranks, bool quiet,
                             const std::function<void(std::size_t, CaseState)>& on_end);

}  // namespace sheetflow::app
