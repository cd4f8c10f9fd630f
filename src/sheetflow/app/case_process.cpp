// fork/exec of a case, its logs, and reading how it ended.
#include "sheetflow/app/case_process.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "sheetflow/io/atomic_file.hpp"
#include "sheetflow/io/sweep_table.hpp"

namespace sheetflow::app {

namespace {

namespace fs = std::filesystem;

// The running binary itself, by its /proc name: the same version runs every case even if the file it was
// started from is rebuilt or removed during the sweep (its checkpoints need that version).
constexpr const char* kOwnBinary = "/proc/self/exe";

// Written by the child before exec (write(2) only: async-signal-safe).
void say(const char* text) {
  const auto n = static_cast<ssize_t>(std::strlen(text));
  if (::write(2, text, static_cast<std::size_t>(n)) != n) return;
}

// What the case printed as its error: from its last "sheetflow: error:" on, else its last lines.
std::string error_text(const std::string& log) {
  const std::string marker = "sheetflow: error: ";
  std::string text;
  if (const auto at = log.rfind(marker); at != std::string::npos) {
    text = log.substr(at + marker.size());
  } else {
    std::size_t from = log.size();
    for (int lines = 0; lines < 6 && from != std::string::npos && from > 0; ++lines) from = log.rfind('\n', from - 1);
    text = log.substr(from == std::string::npos ? 0 : from);
  }
  const auto first = text.find_first_not_of(" \n\t"), last = text.find_last_not_of(" \n\t");
  text = first == std::string::npos ? std::string() : text.substr(first, last - first + 1);
  if (text.size() > 4000) text = text.substr(0, 4000) + " ...";
  return text;
}

void append(const fs::path& file, const std::string& line) {
  std::ofstream out(file, std::ios::app);
  out << line;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

std::vector<std::string> case_arguments(const SweepSettings& s) {
  std::vector<std::string> a{s.command, "case.toml", "-o", "."};
  if (s.command != "run") a.push_back("--no-plot");  // each case's figures: `sheetflow plot` on its folder
  if (s.command == "critical-angle")
    a.insert(a.end(), {"-j", "1"});
  else
    a.insert(a.end(), {"--threads", std::to_string(s.threads)});
  char minutes[32];
  std::snprintf(minutes, sizeof minutes, "%.17g", s.checkpoint_minutes);
  a.insert(a.end(), {"--checkpoint-minutes", minutes, "--checkpoint-steps", std::to_string(s.checkpoint_steps)});
  return a;
}

CaseProcess start_case(const fs::path& dir, std::size_t index, const std::vector<std::string>& args, int rank,
                       const std::string& host) {
  CaseProcess p;
  p.index = index;
  p.dir = dir;
  const auto previous = read_case_status(dir);
  p.status.attempts = (previous ? previous->attempts : 0) + 1;
  p.status.state = CaseState::running;
  p.status.host = host;
  p.status.rank = rank;
  p.status.started_utc = utc_now();
  write_case_status(dir, p.status);

  std::string shown = "sheetflow";
  for (const auto& a : args) shown += " " + a;
  const std::string header = "=== attempt " + std::to_string(p.status.attempts) + " on " + host + " (rank " +
                             std::to_string(rank) + "), " + p.status.started_utc + ": " + shown + "\n";
  append(dir / "stdout.log", header);
  append(dir / "stderr.log", header);
  p.stderr_from = fs::file_size(dir / "stderr.log");

  // Everything the child needs, made before fork: between fork and exec only async-signal-safe calls.
  std::vector<std::string> argv_text{"sheetflow"};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string folder = dir.string();
  const bool angle = args.front() == "critical-angle";
  const pid_t parent = ::getpid();
  p.started = std::chrono::steady_clock::now();
  // The sweep's stop signals are held across fork: a signal arriving before the child has its default
  // handlers back would otherwise be caught by the child's copy of the sweep's handler and lost.
  sigset_t stops, before;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  ::sigprocmask(SIG_BLOCK, &stops, &before);
  p.pid = ::fork();
  if (p.pid == 0) {
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::sigprocmask(SIG_SETMASK, &before, nullptr);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(128 + SIGTERM);  // the sweep died before the line above
    if (::chdir(folder.c_str()) != 0) ::_exit(126);
    const int out = ::open("stdout.log", O_WRONLY | O_APPEND | O_CREAT, 0644);
    const int err = ::open("stderr.log", O_WRONLY | O_APPEND | O_CREAT, 0644);
    if (out < 0 || err < 0 || ::dup2(out, 1) < 0 || ::dup2(err, 2) < 0) ::_exit(126);
    // Inherited across exec and held until the case's process ends, also when its sweep is gone. A case
    // still running from a killed sweep holds it: wait for it, and if it finished meanwhile, do not rerun it.
    const int lock = ::open(".lock", O_RDWR | O_CREAT, 0644);
    if (lock < 0 || ::flock(lock, LOCK_EX) != 0) {
      say("sheetflow: error: cannot lock .lock in the case folder (the file system must support flock, e.g. "
          "Lustre mounted with -o flock)\n");
      ::_exit(126);
    }
    // case_finished (io/sweep_table.cpp), in calls that are safe here.
    if (::access("summary.json", F_OK) == 0 && ::access("checkpoint.bin", F_OK) != 0 &&
        (!angle || ::access("critical_angle.csv", F_OK) == 0))
      ::_exit(0);
    ::execv(kOwnBinary, argv.data());
    say("sheetflow: error: cannot run the sweep's own binary (/proc/self/exe)\n");
    ::_exit(127);
  }
  const int fork_errno = errno;
  ::sigprocmask(SIG_SETMASK, &before, nullptr);
  if (p.pid < 0) throw std::runtime_error("cannot start a process for " + folder + ": " + std::strerror(fork_errno));
  return p;
}

CaseStatus finish_case(const CaseProcess& p, int wait_status, const std::string& command) {
  CaseStatus s = p.status;
  s.ended_utc = utc_now();
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - p.started).count();
  const bool exited = WIFEXITED(wait_status);
  const int signal = exited ? 0 : WTERMSIG(wait_status);
  s.exit_code = exited ? WEXITSTATUS(wait_status) : 128 + signal;
  const bool stopped = s.exit_code == 128 + SIGINT || s.exit_code == 128 + SIGTERM;
  std::string log;
  try {
    log = read_whole_file((p.dir / "stderr.log").string());
    log = p.stderr_from < log.size() ? log.substr(p.stderr_from) : std::string();
  } catch (const std::exception&) {
    log.clear();
  }
  s.error.clear();
  if (s.exit_code == 0 && case_finished(p.dir, command)) {
    s.state = CaseState::done;
  } else if (stopped) {
    s.state = CaseState::interrupted;
  } else {
    s.state = CaseState::failed;
    if (!exited)
      s.error = "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
    else if (s.exit_code == 0)
      s.error = "the case ended without its final outputs (summary.json)";
    else if (s.exit_code == 126 || s.exit_code == 127)
      s.error = "the case could not be started in " + p.dir.string() +
                (error_text(log).empty() ? std::string() : ": " + error_text(log));
    else
      s.error = error_text(log);
    if (s.error.empty()) s.error = "exited with code " + std::to_string(s.exit_code) + " and printed no error";
  }
  write_case_status(p.dir, s);
  return s;
}

}  // namespace sheetflow::app
