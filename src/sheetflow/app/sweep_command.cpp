// `sheetflow sweep SWEEP.toml`: a base case and the parameters to vary, expanded into named cases, each run in
// its own folder by a worker on this machine or on any rank of an MPI job, and collected into sweep.csv.
#include <fcntl.h>
#include <fnmatch.h>
#include <sys/file.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "sheetflow/app/commands.hpp"
#include "sheetflow/app/mpi_ranks.hpp"
#include "sheetflow/app/run_folder.hpp"
#include "sheetflow/app/sweep_schedule.hpp"
#include "sheetflow/io/atomic_file.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/sweep_cases.hpp"
#include "sheetflow/io/sweep_table.hpp"

namespace sheetflow::app {

namespace {

namespace fs = std::filesystem;

struct SweepArgs {
  std::string sweep, output;
  std::optional<unsigned> workers;
  std::vector<std::string> only;  // case names or shell patterns (gamma0pi_seed*): run just these
  bool collect = false, retry_failed = false, list = false, quiet = false;
};

// The plan and its folder: from a sweep file (expanded and checked) or from a folder a sweep wrote.
struct Sweep {
  SweepPlan plan;
  fs::path dir;
  bool from_folder = false;
};

Sweep load(const SweepArgs& a) {
  Sweep s;
  if (fs::is_directory(a.sweep)) {
    if (!a.output.empty())
      throw std::runtime_error("--output applies to a sweep file; " + a.sweep + " is a sweep folder already");
    s.dir = a.sweep;
    s.plan = read_sweep_plan(s.dir);
    s.from_folder = true;
  } else {
    if (!fs::is_regular_file(a.sweep)) throw std::runtime_error(a.sweep + ": no such sweep file or sweep folder");
    const SweepSpec spec = read_sweep_file(a.sweep);
    s.plan = expand_sweep(spec);
    s.dir = a.output.empty() ? fs::path(spec.output_directory) : fs::path(a.output);
  }
  if (a.workers) s.plan.settings.workers = *a.workers;
  return s;
}

// Held while this sweep works in the folder (closed on exec: the cases do not inherit it).
int lock_folder(const fs::path& dir) {
  const fs::path file = dir / ".sweep.lock";
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write in " + dir.string() + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK)
      throw std::runtime_error("another sweep is running in " + dir.string() + " (it holds " + file.string() +
                               "); wait for it to end or stop it first");
    throw std::runtime_error("cannot lock " + file.string() + ": " + std::strerror(errno) +
                             " (the sweep folder's file system must support flock, e.g. Lustre mounted with -o flock)");
  }
  // Left by a sweep killed while replacing sweep.csv or sweep.resolved.toml: never results.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) fs::remove(e.path(), ec);
  return fd;
}

// The case folders with their resolved cases, and the plan; refuses (before writing anything) a folder whose
// existing cases differ from the ones the sweep file makes now.
void write_folders(const Sweep& s) {
  std::vector<std::string> changed;
  for (const SweepCase& c : s.plan.cases) {
    const fs::path file = case_folder(s.dir, c.name) / "case.toml";
    if (s.from_folder) {
      if (!fs::is_regular_file(file))
        throw std::runtime_error(file.string() + " is missing: the sweep folder is damaged");
    } else if (fs::exists(file) && !same_case(read_whole_file(file.string()), c.case_toml)) {
      changed.push_back(c.name);
    }
  }
  if (!changed.empty()) {
    std::string names;
    for (std::size_t k = 0; k < changed.size() && k < 5; ++k) names += (k ? ", " : "") + changed[k];
    if (changed.size() > 5) names += " and " + std::to_string(changed.size() - 5) + " more";
    throw std::runtime_error(s.dir.string() + " holds cases of the same names but other contents (" + names +
                             "): the base case or [set] changed since. Give the sweep another output directory (-o), "
                             "or remove those case folders to run them again");
  }
  for (const SweepCase& c : s.plan.cases) {
    const fs::path dir = case_folder(s.dir, c.name);
    fs::create_directories(dir);
    if (!s.from_folder && !fs::exists(dir / "case.toml"))
      write_file_atomically((dir / "case.toml").string(), c.case_toml);
  }
  write_sweep_plan(s.dir, s.plan);
}

void collect(const Sweep& s) {
  write_file_atomically((s.dir / "sweep.csv").string(), sweep_table(s.dir, s.plan));
}

struct Counts {
  std::size_t done = 0, failed = 0, unfinished = 0, pending = 0;
};

bool matches(const std::string& pattern, const std::string& name) {
  return ::fnmatch(pattern.c_str(), name.c_str(), 0) == 0;
}

bool selected(const std::vector<std::string>& only, const std::string& name) {
  return only.empty() || std::any_of(only.begin(), only.end(), [&](const std::string& p) { return matches(p, name); });
}

// --only: every pattern must name at least one case (a typo would otherwise run nothing, silently).
void check_selection(const Sweep& s, const std::vector<std::string>& only) {
  for (const std::string& pattern : only) {
    const bool any = std::any_of(s.plan.cases.begin(), s.plan.cases.end(),
                                 [&](const SweepCase& c) { return matches(pattern, c.name); });
    if (!any)
      throw std::runtime_error("--only " + pattern + ": no case of " + s.dir.string() +
                               " has that name (see the names with --list)");
  }
}

Counts count(const Sweep& s, const std::vector<std::string>& only = {}) {
  Counts n;
  for (const SweepCase& c : s.plan.cases) {
    if (!selected(only, c.name)) continue;
    const CaseState st = case_state(case_folder(s.dir, c.name), s.plan.settings.command);
    if (st == CaseState::done)
      ++n.done;
    else if (st == CaseState::failed)
      ++n.failed;
    else if (st == CaseState::pending)
      ++n.pending;
    else
      ++n.unfinished;
  }
  return n;
}

std::string counts_text(const Counts& n, std::size_t total) {
  std::string t = std::to_string(n.done) + " of " + std::to_string(total) + " cases done";
  if (n.failed) t += ", " + std::to_string(n.failed) + " failed";
  if (n.unfinished) t += ", " + std::to_string(n.unfinished) + " unfinished (interrupted or still running)";
  if (n.pending) t += ", " + std::to_string(n.pending) + " not started";
  return t;
}

void list(const Sweep& s) {
  std::cout << s.plan.cases.size() << " cases of `sheetflow " << s.plan.settings.command << "` in " << s.dir.string()
            << "/cases/:\n";
  for (const SweepCase& c : s.plan.cases) {
    std::cout << "  " << c.name;
    for (std::size_t k = 0; k < c.values.size(); ++k) std::cout << "  " << s.plan.columns[k] << " = " << c.values[k];
    std::cout << "\n";
  }
}

// Rank 0: everything before the cases run. Returns the cases to run, or nullopt when there is nothing to run
// (--list, --collect).
std::optional<std::vector<std::size_t>> prepare(const SweepArgs& a, const Sweep& s, const Ranks& ranks, int& lock) {
  if (a.list) {
    list(s);
    return std::nullopt;
  }
  if (a.collect) {
    if (!fs::is_directory(s.dir / "cases"))
      throw std::runtime_error(s.dir.string() + " holds no cases yet: nothing to collect");
    collect(s);
    std::cout << s.dir.string() << "/sweep.csv: " << counts_text(count(s), s.plan.cases.size()) << "\n";
    return std::nullopt;
  }
  check_selection(s, a.only);
  fs::create_directories(s.dir / "cases");
  lock = lock_folder(s.dir);
  write_folders(s);
  std::vector<std::size_t> todo;
  std::size_t done = 0, failed = 0, skipped = 0;
  for (std::size_t i = 0; i < s.plan.cases.size(); ++i) {
    if (!selected(a.only, s.plan.cases[i].name)) {
      ++skipped;
      continue;
    }
    const fs::path dir = case_folder(s.dir, s.plan.cases[i].name);
    const CaseState st = case_state(dir, s.plan.settings.command);
    if (st == CaseState::done) {
      ++done;
      // Finished, but its sweep was killed before it could say so: the status follows the outputs.
      if (auto status = read_case_status(dir); status && status->state != CaseState::done) {
        status->state = CaseState::done;
        status->exit_code = 0;
        status->error.clear();
        write_case_status(dir, *status);
      }
    } else if (st == CaseState::failed && !a.retry_failed) {
      ++failed;
    } else {
      todo.push_back(i);
    }
  }
  if (!a.quiet) {
    std::fprintf(stderr, "sweep: %zu cases of `sheetflow %s`: %zu done, %zu to run", s.plan.cases.size(),
                 s.plan.settings.command.c_str(), done, todo.size());
    if (failed) std::fprintf(stderr, ", %zu failed earlier (kept; --retry-failed runs them again)", failed);
    if (skipped) std::fprintf(stderr, ", %zu left out by --only", skipped);
    std::fprintf(stderr, "; %d rank(s) x %u worker(s); output %s\n", ranks.size(), s.plan.settings.workers,
                 s.dir.string().c_str());
  }
  return todo;
}

int sweep(const SweepArgs& a) {
  Ranks ranks;
  Sweep s;
  std::vector<std::size_t> todo;
  int lock = -1;
  if (ranks.rank() == 0) {
    std::optional<std::vector<std::size_t>> run;
    try {
      s = load(a);
      run = prepare(a, s, ranks, lock);
    } catch (...) {
      ranks.broadcast("stop\n");  // the other ranks end quietly; this one says why
      throw;
    }
    if (!run) {
      ranks.broadcast("stop\n");
      return 0;
    }
    todo = *run;
    ranks.broadcast("run\n" + fs::absolute(s.dir).string() + "\n" + sweep_plan_toml(s.plan));
  } else {
    const std::string message = ranks.broadcast("");
    if (message.rfind("run\n", 0) != 0) return 0;
    const std::size_t end = message.find('\n', 4);
    s.dir = message.substr(4, end - 4);
    try {
      s.plan = parse_sweep_plan(message.substr(end + 1), "the sweep plan from rank 0");
    } catch (const std::exception& e) {
      std::cerr << "sheetflow: error on rank " << ranks.rank() << ": " << e.what() << "\n";
      ranks.abort(1);  // rank 0 would wait for this one for ever
    }
  }

  ScheduleOutcome outcome;
  try {
    outcome = run_schedule(s.plan, s.dir, todo, ranks, a.quiet, [&](std::size_t, CaseState) { collect(s); });
  } catch (const std::exception& e) {
    if (!ranks.mpi()) throw;
    std::cerr << "sheetflow: error on rank " << ranks.rank() << ": " << e.what() << "\n";
    ranks.abort(1);  // the other ranks would wait for this one for ever
  }
  if (ranks.rank() != 0) return outcome.stop_signal ? 128 + outcome.stop_signal : 0;

  collect(s);
  std::cout << s.dir.string() << "/sweep.csv: " << counts_text(count(s), s.plan.cases.size()) << "\n";
  const Counts n = count(s, a.only);  // the exit status is of the cases asked for
  if (lock >= 0) ::close(lock);
  if (outcome.stop_signal) {
    std::cerr << "sheetflow: sweep stopped by signal " << outcome.stop_signal
              << "; the running cases checkpointed. Continue with the same command (or: sheetflow sweep "
              << s.dir.string() << ")\n";
    return 128 + outcome.stop_signal;
  }
  if (n.failed || n.unfinished || n.pending) {
    std::cerr << "sheetflow: " << n.failed << " case(s) failed, " << n.unfinished + n.pending
              << " not finished; each failed case's error is in sweep.csv and " << s.dir.string()
              << "/cases/NAME/status.toml, its output in stderr.log there\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_sweep_command(CLI::App& cli) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = cli.add_subcommand(
      "sweep",
      "Run the cases of a sweep file (a base case and the parameters to vary) on local workers or MPI ranks; "
      "collect sweep.csv");
  sub->add_option("sweep", args->sweep,
                  "Sweep file (TOML), or the folder a sweep wrote (reruns or collects the cases recorded there)")
      ->required();
  sub->add_option("-o,--output", args->output, "Output folder (overrides [output] directory of the sweep file)");
  sub->add_option("-w,--workers", args->workers,
                  "Cases each sweep process runs at once (overrides `workers`; per rank under MPI)")
      ->check(CLI::Range(1u, 1024u));
  sub->add_option("--only", args->only,
                  "Run only these cases: names or shell patterns (quoted), e.g. --only 'gamma0pi_seed*' "
                  "gamma1pi_seed2; the others are left as they are");
  sub->add_flag("--collect", args->collect, "Only rebuild sweep.csv from the case folders, running nothing");
  sub->add_flag("--retry-failed", args->retry_failed,
                "Run the cases that failed before again (default: kept as failed)");
  sub->add_flag("--list", args->list, "Print the cases (names and parameters) and exit, writing nothing");
  sub->add_flag("-q,--quiet", args->quiet, "No progress output");
  sub->callback([args]() {
    if (const int code = sweep(*args); code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace sheetflow::app
