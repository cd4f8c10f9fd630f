// `sheetflow resume RUN_DIR`: continues an interrupted run from its latest checkpoint, with the command and
// settings recorded in RUN_DIR/run.toml and the case in RUN_DIR/case.resolved.toml.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "sheetflow/app/commands.hpp"
#include "sheetflow/app/run_options.hpp"

namespace sheetflow::app {

namespace {

struct ResumeArgs {
  std::string dir;
  bool quiet = false, no_plot = false, restart_snapshots = false;
  double stop_at_s = 0.0;
  int threads = -1;  // -1: the count the run was started with (run.toml)
};

int resume(const ResumeArgs& a) {
  namespace fs = std::filesystem;
  const fs::path dir(a.dir);
  if (!fs::is_directory(dir)) throw std::runtime_error(a.dir + " is not a folder");
  RunOptions o = read_run_record(dir);
  const fs::path resolved = dir / "case.resolved.toml";
  if (!fs::exists(resolved)) throw std::runtime_error(resolved.string() + " is missing: not a run folder");
  if (o.command != "critical-angle" && !fs::exists(dir / "checkpoint.bin") && fs::exists(dir / "summary.json")) {
    std::cout << a.dir << ": the run is finished (summary.json, no checkpoint); nothing to resume\n";
    return 0;
  }
  o.case_file = resolved.string();
  o.output = a.dir;
  o.quiet = a.quiet;
  o.no_plot = o.no_plot || a.no_plot;
  o.stop_at_s = a.stop_at_s;
  o.resuming = true;
  o.restart_snapshots = a.restart_snapshots;
  if (a.threads >= 0 && a.threads != o.threads) {
    if (!a.quiet)
      std::cerr << "  --threads " << a.threads << ": continuing with another thread count than the run's " << o.threads
                << " (the same physics; not bit for bit the files of an uninterrupted run)\n";
    o.threads = a.threads;
  }
  if (o.command == "run") return run_case(o);
  if (o.command == "sheet-flow") return run_sheet_flow_case(o);
  return run_critical_angle_case(o);
}

}  // namespace

void add_resume_command(CLI::App& cli) {
  auto args = std::make_shared<ResumeArgs>();
  CLI::App* sub = cli.add_subcommand(
      "resume", "Continue an interrupted run (run, sheet-flow or critical-angle) from its latest checkpoint");
  sub->add_option("run_dir", args->dir, "The run's output folder")->required();
  sub->add_flag("-q,--quiet", args->quiet, "No progress output");
  sub->add_flag("--no-plot", args->no_plot, "Do not draw the figures at the end");
  sub->add_option("--stop-at-s", args->stop_at_s,
                  "Stop again after this much simulated time (s, from the run's start) with a checkpoint")
      ->check(CLI::PositiveNumber);
  sub->add_option("--threads", args->threads,
                  "Continue with this many OpenMP threads (0: every core) instead of the run's own count; the "
                  "files then differ from an uninterrupted run's by round-off")
      ->check(CLI::Range(0, 1024));
  sub->add_flag("--restart-snapshots", args->restart_snapshots,
                "run, sheet-flow: start a new snapshot file at the checkpoint's time, dropping the frames before "
                "it (for a run folder moved without its snapshots.h5.partial); the other outputs are whole");
  sub->callback([args]() {
    if (const int code = resume(*args); code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace sheetflow::app
