// Runs one of the shipped plotting scripts (tools/) on a run folder, with Debian's python3.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace sheetflow::app {

// Prints a note and returns false (never throws) when python3 or the script is missing or fails:
// the numerical results are already written.
bool run_plot_script(const std::string& script, const std::filesystem::path& run_dir);
// The same with any arguments (each quoted for the shell).
bool run_plot_script(const std::string& script, const std::vector<std::string>& args);

// The interpreter the scripts run with: $SHEETFLOW_PYTHON if set, else /usr/bin/python3 if it exists (Debian's,
// with python3-matplotlib), else the first python3 on PATH.
std::string plot_python();

// True if plot_python() runs and imports every one of `modules` (e.g. {"matplotlib", "numpy"}).
bool plot_python_imports(const std::vector<std::string>& modules);

// What one script run did: `ok` if it was found and exited with status 0; `figures`, the files it reported
// (its stdout lines "plot: PATH", one figure each, and "table: PATH", the table of a figure); `failure`, why not
// when !ok.
struct PlotScriptOutcome {
  bool ok = false;
  std::vector<std::filesystem::path> figures;
  std::string failure;
};
// Runs tools/SCRIPT ARGS like run_plot_script, but prints nothing of its own: the script's stderr passes
// through, its other stdout lines are copied to stdout, and the "plot:" and "table:" lines are returned instead.
PlotScriptOutcome run_plot_script_collecting(const std::string& script, const std::vector<std::string>& args);

}  // namespace sheetflow::app
