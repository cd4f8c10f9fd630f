// The run folder: created on demand, refused when it holds a different run, written atomically.
#pragma once

#include <filesystem>
#include <string>

#include "sheetflow/io/snapshot_writer.hpp"

namespace sheetflow::app {

// Creates `dir` and writes case.resolved.toml. A folder that already holds a run of a different resolved
// case is refused unless `overwrite`; rerunning the same case replaces its outputs. `replaced_other` (if
// given) tells whether a different case was overwritten, so that callers can drop its partial results.
std::filesystem::path prepare_run_folder(const std::string& dir, const std::string& resolved_case, bool overwrite,
                                         bool* replaced_other = nullptr);

// After a run stopped on an error (a run-time guard): says on stderr what the folder now holds — the
// outputs up to the last sound output time (`.partial`), failed_state.csv, and checkpoint.bin if one was saved.
void report_failed_run(const std::filesystem::path& dir);

// Whether an earlier resolved case text describes the same case as `resolved` (comment lines and
// output.directory aside; the earlier one read back through this version's reader, so that a key added since
// with its default does not make it "different").
bool same_case(const std::string& previous, const std::string& resolved);

// `resume --restart-snapshots`: the snapshot file starts again at time t_s (s) with no earlier frame, the
// next frame where the checkpoint's file would have had it. Says so on stderr unless quiet.
void restart_snapshots(SnapshotWriter::Resume& resume, double t_s, bool quiet);

void write_text_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace sheetflow::app
