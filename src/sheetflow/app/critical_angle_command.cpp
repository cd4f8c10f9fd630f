// `sheetflow critical-angle CASE.toml`: the tilting-bed experiment over shapes and seeds (SPEC §6, figure 3).
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#include "sheetflow/app/commands.hpp"
#include "sheetflow/app/plot_script.hpp"
#include "sheetflow/app/run_folder.hpp"
#include "sheetflow/app/run_options.hpp"
#include "sheetflow/app/stop_signal.hpp"
#include "sheetflow/io/atomic_file.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/critical_angle_table.hpp"
#include "sheetflow/io/progress.hpp"
#include "sheetflow/protocols/critical_angle.hpp"
#include "sheetflow/scene/scene_builder.hpp"

namespace sheetflow::app {

namespace {


int run(const RunOptions& a) {
  namespace fs = std::filesystem;
  CaseSpec spec = read_case_file(a.case_file);
  if (!spec.critical_angle)
    throw CaseError(a.case_file + ": no [critical_angle] table; this command needs one (see examples/critical_angle/)");
  if (!a.output.empty()) spec.output.directory = a.output;
  const std::vector<CriticalAngleJob> jobs = critical_angle_jobs(spec);
  // Build the first bed of every shape now, so that a case that cannot be built is refused before the
  // output folder is touched (and not hours later, at that shape's turn).
  for (const CriticalAngleJob& job : jobs)
    if (job.repeat == 0) (void)build_world(case_for_job(spec, job));
  bool replaced_other = false;
  const fs::path dir = prepare_run_folder(spec.output.directory, write_case_toml(spec), a.overwrite, &replaced_other);
  // Repeats of the case that was overwritten are not results of this one.
  if (replaced_other) fs::remove_all(dir / "repeats");
  fs::create_directories(dir / "repeats");
  RunOptions opts = a;
  opts.command = "critical-angle";
  write_run_record(dir, opts);

  std::vector<std::optional<CriticalAngleRow>> rows(jobs.size());
  std::size_t todo = 0;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    // A repeat finished by an earlier, interrupted invocation is kept, not rerun.
    // A row is kept only if it is this job's (same shape and seed), as its file name suggests.
    const auto done = read_critical_angle_csv((dir / "repeats" / (jobs[k].name() + ".csv")).string());
    if (done && done->size() == 1 && done->front().r2_over_r1 == jobs[k].r2_over_r1 &&
        done->front().gamma2_rad == jobs[k].gamma2_rad && done->front().seed == jobs[k].seed)
      rows[k] = done->front();
    else
      ++todo;
  }
  if (!a.quiet)
    std::fprintf(stderr, "critical angle: %zu repeats (%zu shapes), %zu to run, %u worker(s); output %s\n", jobs.size(),
                 jobs.back().shape_index + 1, todo, a.jobs, dir.string().c_str());

  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  std::size_t finished = 0;
  double busy_seconds = 0.0;
  std::exception_ptr error;
  bool stopped = false;
  const auto start = std::chrono::steady_clock::now();
  auto worker = [&]() {
    for (;;) {
      const std::size_t k = next++;
      if (k >= jobs.size()) return;
      if (rows[k]) continue;
      const CriticalAngleJob& job = jobs[k];
      try {
        const auto on_hold = [&](const HoldRecord& h) {
          if (a.quiet) return;
          const char* phase = h.phase == HoldRecord::Phase::bracket ? "bracket"
                              : h.phase == HoldRecord::Phase::refine ? "refine "
                                                                     : "repose ";
          std::lock_guard<std::mutex> lock(mutex);
          std::fprintf(stderr, "  [%zu/%zu %s] %s %5.2f deg  held %.2f s  mean down-slope displacement %.3g m%s\n",
                       k + 1, jobs.size(), job.name().c_str(), phase, h.angle_deg, h.held_s, h.mean_displacement_m,
                       h.moved ? "  (moving)" : "");
        };
        // A repeat interrupted part-way continues from its own checkpoint (between holds, or in the settling).
        const fs::path checkpoint = dir / "repeats" / (job.name() + ".checkpoint.bin");
        std::optional<std::string> saved;
        if (fs::exists(checkpoint)) saved = read_whole_file(checkpoint.string());
        CriticalAngleControl control;
        control.resume = saved ? &*saved : nullptr;
        control.every = {a.checkpoint_steps, 60.0 * a.checkpoint_minutes};
        control.save = [&](const std::string& bytes) { write_text_atomically(checkpoint, bytes); };
        control.stop_requested = []() { return StopOnSignal::requested(); };
        if (saved && !a.quiet) {
          std::lock_guard<std::mutex> lock(mutex);
          std::fprintf(stderr, "  [%zu/%zu %s] continuing from %s\n", k + 1, jobs.size(), job.name().c_str(),
                       checkpoint.c_str());
        }
        const CriticalAngleOutcome out = run_critical_angle_job(spec, job, on_hold, control);
        if (!out.finished) {
          std::lock_guard<std::mutex> lock(mutex);
          stopped = true;
          next = jobs.size();  // no new repeat starts
          return;
        }
        const CriticalAngleRow row = to_row(out);
        write_text_atomically(dir / "repeats" / (job.name() + ".holds.csv"), holds_csv(out.tilt, out.d_n_m));
        write_text_atomically(dir / "repeats" / (job.name() + ".csv"),
                              critical_angle_csv_header() + "\n" + to_csv_line(row) + "\n");
        fs::remove(checkpoint);
        std::lock_guard<std::mutex> lock(mutex);
        rows[k] = row;
        ++finished;
        busy_seconds += out.wall_seconds;
        if (!a.quiet) {
          const double per_job = busy_seconds / static_cast<double>(finished);
          const double eta = per_job * static_cast<double>(todo - finished) / a.jobs;
          std::fprintf(stderr,
                       "repeat %zu of %zu done (%s): critical %.2f deg, repose %.2f deg, by the slip criterion %.2f deg, "
                       "%.0f s; ETA %s\n",
                       finished, todo, job.name().c_str(), row.critical_deg, row.repose_deg, row.slip_deg,
                       out.wall_seconds, format_duration(eta).c_str());
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next = jobs.size();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  {
    StopOnSignal stop_on_signal;
    for (unsigned t = 0; t < std::max(1u, a.jobs); ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
  if (stopped) {
    if (StopOnSignal::requested()) std::cerr << "sheetflow: stopped by signal " << StopOnSignal::signal_number() << "\n";
    std::cout << "stopped with the unfinished repeats checkpointed (" << (dir / "repeats").string()
              << "/*.checkpoint.bin); continue with: sheetflow resume " << dir.string() << "\n";
    return StopOnSignal::requested() ? 128 + StopOnSignal::signal_number() : 0;
  }

  std::string csv = critical_angle_csv_header() + "\n";
  std::vector<CriticalAngleRow> all;
  for (const auto& r : rows) {
    csv += to_csv_line(*r) + "\n";
    all.push_back(*r);
  }
  write_text_atomically(dir / "critical_angle.csv", csv);
  write_text_atomically(dir / "summary.json", critical_angle_summary_json(all));
  if (!a.quiet)
    std::fprintf(stderr, "done in %s\n",
                 format_duration(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()).c_str());
  if (!a.no_plot) run_plot_script("plot_critical_angle.py", dir);
  std::cout << "results: " << dir.string() << "/ (critical_angle.csv, summary.json, "
            << (a.no_plot ? "" : "figure3.png, ") << "repeats/)\n";
  return 0;
}

}  // namespace

int run_critical_angle_case(const RunOptions& o) { return run(o); }

void add_critical_angle_command(CLI::App& cli) {
  auto args = std::make_shared<RunOptions>();
  CLI::App* sub = cli.add_subcommand("critical-angle", "Tilting-bed experiment: critical angle against grain shape");
  sub->add_option("case", args->case_file, "Case file (TOML) with a [critical_angle] table")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "Output folder (overrides output.directory)");
  sub->add_option("-j,--jobs", args->jobs, "Repeats run at once (threads)")->check(CLI::Range(1u, 256u));
  sub->add_flag("--overwrite", args->overwrite, "Replace an output folder that holds a different case");
  sub->add_flag("--no-plot", args->no_plot, "Do not draw figure3.png");
  sub->add_flag("-q,--quiet", args->quiet, "No progress output");
  sub->add_option("--checkpoint-minutes", args->checkpoint_minutes,
                  "Wall-clock minutes between a repeat's checkpoints (repeats/NAME.checkpoint.bin, between holds); 0: "
                  "not by time")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--checkpoint-steps", args->checkpoint_steps, "Time steps between a repeat's checkpoints; 0: not by steps")
      ->capture_default_str();
  sub->callback([args]() {
    if (const int code = run(*args); code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace sheetflow::app
