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

}  // namespace sheetflow::app
