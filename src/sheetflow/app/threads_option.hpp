// The --threads option shared by the commands that run one simulation.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace sheetflow::app {

// Adds `--threads N` (OpenMP threads of the step; default 1, 0 means every core of this machine). One thread
// by default: results then repeat on any machine, and runs side by side do not fight for cores (a thread
// descheduled at a barrier stalls the others).
void add_threads_option(CLI::App* sub, int& threads);

// The thread count a run uses for `--threads N`: N, or every core when N is 0.
int resolve_threads(int requested);

// Called first in main: when the command line asks for more than one thread and OMP_WAIT_POLICY is not set,
// runs the program again with OMP_WAIT_POLICY=active, so that threads spin between the step's parallel
// parts instead of sleeping (libgomp reads the policy once, when it is loaded: it cannot be set later).
// Measured on the King bed: two threads 1.7x one with spinning, 1.0-1.4x with libgomp's default and
// slower than one when sleeping (docs/PERFORMANCE.md). Returns only if it did not re-run.
void spin_waiting_threads_when_asked(int argc, char** argv);

// For a run's header: "1 thread", or "2 threads (OMP_WAIT_POLICY=active)" naming how they wait.
std::string threads_text(int threads);

}  // namespace sheetflow::app
