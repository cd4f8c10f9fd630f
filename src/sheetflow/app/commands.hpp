// Registration of the `sheetflow` subcommands; each lives in its own file in app/.
#pragma once

#include <CLI/CLI.hpp>

#include "sheetflow/app/run_options.hpp"

namespace sheetflow::app {

// Each adds its subcommand to `cli`; the callback runs the command and returns through the process exit code.
void add_shape_command(CLI::App& cli);
void add_run_command(CLI::App& cli);
void add_critical_angle_command(CLI::App& cli);
void add_sheet_flow_command(CLI::App& cli);
void add_report_command(CLI::App& cli);
void add_plot_command(CLI::App& cli);
void add_resume_command(CLI::App& cli);
void add_sweep_command(CLI::App& cli);

// The run commands themselves, for `resume`: each returns the process exit code.
int run_case(const RunOptions& options);
int run_sheet_flow_case(const RunOptions& options);
int run_critical_angle_case(const RunOptions& options);

}  // namespace sheetflow::app
