// `sheetflow sheet-flow CASE.toml`: a bed under wave periods, its transport per half cycle (SPEC §7).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "sheetflow/app/commands.hpp"
#include "sheetflow/app/plot_script.hpp"
#include "sheetflow/app/run_folder.hpp"
#include "sheetflow/app/run_options.hpp"
#include "sheetflow/app/stop_signal.hpp"
#include "sheetflow/app/threads_option.hpp"
#include "sheetflow/io/binary_stream.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/atomic_file.hpp"
#include "sheetflow/io/checkpoint.hpp"
#include "sheetflow/io/sheet_flow_writer.hpp"
#include "sheetflow/io/snapshot_writer.hpp"
#include "sheetflow/io/state_file.hpp"
#include "sheetflow/protocols/sheet_flow.hpp"
#include "sheetflow/scene/scene_builder.hpp"

namespace sheetflow::app {

namespace {

// The sheet-flow files, and a snapshot at each flux sample when one is due.
class SinkWithSnapshots final : public SheetFlowSink {
 public:
  SinkWithSnapshots(SheetFlowWriter& files, SnapshotWriter* snapshots) : files_(files), snapshots_(snapshots) {}
  void flux(const Simulation& sim, const FluxSample& f) override {
    files_.flux(sim, f);
    if (snapshots_) snapshots_->observe(sim);
  }
  void profile(const Simulation& sim, std::size_t period, double phase) override { files_.profile(sim, period, phase); }
  void cycle(const CycleRecord& c) override { files_.cycle(c); }

 private:
  SheetFlowWriter& files_;
  SnapshotWriter* snapshots_;
};

std::string shape_name(const CaseSpec& spec) {
  std::string name;
  for (const auto& g : spec.grains) {
    const std::string n = g.shape == ShapeKind::sphere ? "spheres" : "composites";
    if (name.find(n) == std::string::npos) name += (name.empty() ? "" : "+") + n;
  }
  return name.empty() ? "none" : name;
}

int run(const RunOptions& a) {
  namespace fs = std::filesystem;
  CaseSpec spec = read_case_file(a.case_file);
  if (!spec.sheet_flow)
    throw CaseError(a.case_file + ": no [sheet_flow] table; this command needs one (see examples/king1991/)");
  if (!a.output.empty()) spec.output.directory = a.output;
  World world = build_world(spec);
  std::size_t mobile = 0, fixed = 0;
  for (std::size_t i = 0; i < world.bodies.size(); ++i) (world.bodies.frozen(i) ? fixed : mobile)++;
  EngineSetup setup;
  RunOptions opts = a;
  opts.command = "sheet-flow";
  opts.threads = resolve_threads(a.threads);
  const int threads = opts.threads;
  auto sim = make_simulation(spec, std::move(world), &setup, threads);
  const std::string resolved = write_case_toml(spec);
  const fs::path dir = prepare_run_folder(spec.output.directory, resolved, a.overwrite);

  const SheetFlowSpec& f = *spec.sheet_flow;
  SheetFlowSettings s;
  s.period_s = spec.fluid->free_stream.period_s;
  s.velocity_scale_m_per_s = std::abs(spec.fluid->free_stream.amplitude_m_per_s);
  s.settle_s = f.settle_s;
  s.periods = f.periods;
  s.discarded_periods = f.discarded_periods;
  s.profile_phases = f.profile_phases;
  s.output_interval_s = spec.output.interval_s;
  s.levels = {f.bin_m, f.sheet_concentration, f.bed_concentration, f.moving_fraction};
  const double total_s = s.settle_s + static_cast<double>(s.periods) * s.period_s;
  if (!a.quiet)
    std::fprintf(stderr,
                 "%s\n  %zu mobile bodies (%s), %zu fixed; tan(beta) = %g; dt = %.4g s = t_c/%.1f; settle %.3g s, "
                 "then %zu periods of %.4g s (first %zu not scored); %s\n",
                 spec.title.c_str(), mobile, shape_name(spec).c_str(), fixed, spec.domain.bed_slope, setup.time_step.dt,
                 setup.time_step.steps_per_contact(), s.settle_s, s.periods, s.period_s, s.discarded_periods,
                 threads_text(threads).c_str());
  // A checkpoint left by an interrupted run of this case (the folder holds this case: prepare_run_folder
  // checked it) is continued, by `resume` or by the same command again; --overwrite starts again.
  const fs::path checkpoint = dir / "checkpoint.bin";
  if (a.overwrite) fs::remove(checkpoint);
  write_run_record(dir, opts);
  std::optional<SheetFlowState> resume;
  std::unique_ptr<SheetFlowWriter> writer;
  SnapshotWriter::Resume snapshot_resume;
  if (fs::exists(checkpoint)) {
    BinaryIn blob(read_checkpoint(checkpoint.string(), *sim), checkpoint.string());
    std::string state, sizes;
    blob.get(state);
    blob.get(sizes);
    blob.get(snapshot_resume.frames);
    blob.get(snapshot_resume.next_time_s);
    if (a.restart_snapshots) restart_snapshots(snapshot_resume, sim->world().time, a.quiet);
    resume = SheetFlowState::decode(state);
    writer = std::make_unique<SheetFlowWriter>(dir.string(), sizes);
    if (!a.quiet)
      std::fprintf(stderr, "  continuing from %s at t = %.4g s\n", checkpoint.c_str(), sim->world().time);
  } else {
    if (a.resuming && !a.quiet)
      std::fprintf(stderr, "  no checkpoint in %s: starting the run from its beginning\n", dir.c_str());
    writer = std::make_unique<SheetFlowWriter>(dir.string());
  }
  std::optional<SnapshotWriter> snapshots;
  if (spec.output.snapshot_interval_s > 0.0) {
    const std::string h5 = (dir / "snapshots.h5").string();
    const SnapshotFileInfo info{spec.title, resolved};
    if (resume) snapshots.emplace(h5, *sim, info, spec.output.snapshot_interval_s, snapshot_resume);
    else snapshots.emplace(h5, *sim, info, spec.output.snapshot_interval_s);
  }
  SinkWithSnapshots sink(*writer, snapshots ? &*snapshots : nullptr);
  SheetFlowControl control;
  control.resume = resume ? &*resume : nullptr;
  control.stop_at_s = a.stop_at_s;
  control.checkpoint_every = {a.checkpoint_steps, 60.0 * a.checkpoint_minutes};
  StopOnSignal stop_on_signal;
  control.stop_requested = []() { return StopOnSignal::requested(); };
  control.encode_checkpoint = [&](const SheetFlowState& st) {
    BinaryOut blob;
    blob.put(st.encode());
    blob.put(writer->sizes());
    const SnapshotWriter::Resume sr = snapshots ? snapshots->resume_state() : SnapshotWriter::Resume{};
    blob.put(sr.frames);
    blob.put(sr.next_time_s);
    return checkpoint_bytes(*sim, blob.bytes());
  };
  control.save_checkpoint = [&](const std::string& bytes) {
    if (snapshots) snapshots->flush();  // every frame the checkpoint counts is on disk
    write_file_atomically(checkpoint.string(), bytes);
  };
  Progress progress("sheet-flow", total_s, a.quiet);
  SheetFlowResult r;
  try {
    r = run_sheet_flow(*sim, s, sink, &progress, control);
  } catch (...) {
    write_state_file((dir / "failed_state.csv").string(), sim->world());
    report_failed_run(dir);
    throw;
  }
  if (!r.finished) {
    if (StopOnSignal::requested()) std::cerr << "sheetflow: stopped by signal " << StopOnSignal::signal_number() << "\n";
    std::cout << "stopped at t = " << sim->world().time << " s with a checkpoint (" << checkpoint.string()
              << "); continue with: sheetflow resume " << dir.string() << "\n";
    // A stop asked for by --stop-at-s is a success.
    return StopOnSignal::requested() ? 128 + StopOnSignal::signal_number() : 0;
  }
  writer->finish();
  if (snapshots) snapshots->finish(*sim);
  write_state_file((dir / "final_state.csv").string(), sim->world());
  SheetFlowSummary sum;
  sum.title = spec.title;
  sum.shape = shape_name(spec);
  sum.bed_slope = spec.domain.bed_slope;
  sum.period_s = s.period_s;
  sum.amplitude_m_per_s = spec.fluid->free_stream.amplitude_m_per_s;
  sum.mobile_bodies = mobile;
  sum.fixed_bodies = fixed;
  sum.dt_s = setup.time_step.dt;
  sum.steps = sim->world().step;
  sum.wall_seconds = r.wall_seconds;
  write_text_atomically(dir / "summary.json", sheet_flow_summary_json(sum, r.cycles));
  fs::remove(checkpoint);  // the run is complete
  if (!a.quiet) {
    for (const auto& c : r.cycles)
      if (c.scored && c.part != "period")
        std::fprintf(stderr, "  period %zu %-11s Q = %.4g m^2 (peak q %.4g m^2/s)\n", c.period, c.part.c_str(),
                     c.transport_m2, c.peak_rate_m2_per_s);
    std::fprintf(stderr, "done: %llu steps in %s (this invocation)\n", static_cast<unsigned long long>(r.steps),
                 format_duration(r.wall_seconds).c_str());
  }
  if (!a.no_plot) run_plot_script("plot_sheet_flow.py", dir);
  std::string files = "flux.csv, cycles.csv, profiles.csv, summary.json, final_state.csv";
  if (snapshots) files += ", snapshots.h5, snapshots.xdmf/.xmf";
  if (!a.no_plot) files += ", flux.png, profiles.png";
  std::cout << "results: " << dir.string() << "/ (" << files << ")\n";
  return 0;
}

}  // namespace

int run_sheet_flow_case(const RunOptions& o) { return run(o); }

void add_sheet_flow_command(CLI::App& cli) {
  auto args = std::make_shared<RunOptions>();
  CLI::App* sub = cli.add_subcommand("sheet-flow", "Sheet flow under waves: transport per half cycle (King's tunnel)");
  sub->add_option("case", args->case_file, "Case file (TOML) with [fluid] and [sheet_flow] tables")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "Output folder (overrides output.directory)");
  sub->add_flag("--overwrite", args->overwrite, "Replace an output folder that holds a different case");
  sub->add_flag("--no-plot", args->no_plot, "Do not draw flux.png and profiles.png");
  add_threads_option(sub, args->threads);
  sub->add_flag("-q,--quiet", args->quiet, "No progress output");
  add_checkpoint_options(sub, *args);
  sub->callback([args]() {
    if (const int code = run(*args); code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace sheetflow::app
