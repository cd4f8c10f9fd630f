// The case status file in TOML.
#include "sheetflow/io/case_status.hpp"

#include <toml++/toml.h>

#include <ctime>
#include <sstream>
#include <stdexcept>

#include "sheetflow/io/atomic_file.hpp"

namespace sheetflow {

namespace {

const char* const kStates[] = {"pending", "running", "done", "failed", "interrupted"};

}  // namespace

std::string state_name(CaseState s) {
  return kStates[static_cast<int>(s)];
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

void write_case_status(const std::filesystem::path& case_dir, const CaseStatus& s) {
  const toml::table t{{"state", state_name(s.state)},
                      {"attempts", static_cast<std::int64_t>(s.attempts)},
                      {"exit_code", s.exit_code},
                      {"error", s.error},
                      {"host", s.host},
                      {"rank", s.rank},
                      {"started_utc", s.started_utc},
                      {"ended_utc", s.ended_utc},
                      {"wall_seconds", s.wall_seconds}};
  std::ostringstream text;
  text << "# What `sheetflow sweep` last did with this case; written by the sweep process that ran it.\n" << t << "\n";
  write_file_atomically((case_dir / "status.toml").string(), text.str());
}

std::optional<CaseStatus> read_case_status(const std::filesystem::path& case_dir) {
  const std::filesystem::path file = case_dir / "status.toml";
  if (!std::filesystem::exists(file)) return std::nullopt;
  toml::table t;
  try {
    t = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(file.string() + ": unreadable (" + std::string(e.description()) + ")");
  }
  CaseStatus s;
  const std::string state = t["state"].value_or(std::string{});
  bool known = false;
  for (int k = 0; k < 5; ++k)
    if (state == kStates[k]) s.state = static_cast<CaseState>(k), known = true;
  if (!known) throw std::runtime_error(file.string() + ": unknown state \"" + state + "\"");
  s.attempts = static_cast<unsigned>(t["attempts"].value_or(std::int64_t{0}));
  s.exit_code = static_cast<int>(t["exit_code"].value_or(std::int64_t{0}));
  s.error = t["error"].value_or(std::string{});
  s.host = t["host"].value_or(std::string{});
  s.rank = static_cast<int>(t["rank"].value_or(std::int64_t{0}));
  s.started_utc = t["started_utc"].value_or(std::string{});
  s.ended_utc = t["ended_utc"].value_or(std::string{});
  s.wall_seconds = t["wall_seconds"].value_or(0.0);
  return s;
}

}  // namespace sheetflow
