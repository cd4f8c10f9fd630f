// SWEEP_DIR/cases/NAME/status.toml: what the sweep last did with a case (running, done, failed with its error,
// interrupted), written atomically by the sweep process that ran it, so a kill never leaves half a status.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace sheetflow {

// pending: never started. running: started, and not ended by a sweep still alive to record it (still
// running, or its sweep was killed). interrupted: stopped by a signal with a checkpoint.
enum class CaseState { pending, running, done, failed, interrupted };

std::string state_name(CaseState s);

struct CaseStatus {
  CaseState state = CaseState::pending;
  unsigned attempts = 0;               // times the case was started, over every run of the sweep
  int exit_code = 0;                   // of the last attempt; 128 + n: signal n
  std::string error;                   // failed: what the case printed as its error (or how it died)
  std::string host;                    // where the last attempt ran
  int rank = 0;                        // MPI rank of that sweep process (0 without MPI)
  std::string started_utc, ended_utc;  // ISO 8601
  double wall_seconds = 0.0;           // of the last attempt
};

void write_case_status(const std::filesystem::path& case_dir, const CaseStatus& s);
// nullopt when the case has no status file; throws std::runtime_error naming the file if it is unreadable.
std::optional<CaseStatus> read_case_status(const std::filesystem::path& case_dir);

// Now, as ISO 8601 UTC ("2025-01-31T12:00:00Z").
std::string utc_now();

}  // namespace sheetflow
