// The run folder: created on demand, refused when it holds a different run, written atomically.
#pragma once

#include <filesystem>
#include <string>

namespace sheetflow::app {

// Creates `dir` and writes case.resolved.toml. A folder that already holds a run of a different resolved
// case is refused unless `overwrite`; rerunning the same case replaces its outputs. `replaced_other` (if
// given) tells whether a different case was overwritten, so that callers can drop its partial results.
std::filesystem::path prepare_run_folder(const std::string& dir, const std::string& resolved_case, bool overwrite,
                                         bool* replaced_other = nullptr);

void write_text_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace sheetflow::app
