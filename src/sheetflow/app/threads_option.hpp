// The --threads option shared by the commands that run one simulation.
#pragma once

#include <CLI/CLI.hpp>

namespace sheetflow::app {

// Adds `--threads N` (OpenMP threads of the step; default 1, 0 means every core of this machine). One thread
// by default: results then repeat on any machine, and runs side by side do not fight for cores (a thread
// descheduled at a barrier stalls the others).
void add_threads_option(CLI::App* sub, int& threads);

// The thread count a run uses for `--threads N`: N, or every core when N is 0.
int resolve_threads(int requested);

}  // namespace sheetflow::app
