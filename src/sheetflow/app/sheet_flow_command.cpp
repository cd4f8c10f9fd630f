// `sheetflow sheet-flow CASE.toml`: a bed under wave periods, its transport per half cycle (SPEC §7).
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "sheetflow/app/commands.hpp"
#include "sheetflow/app/plot_script.hpp"
#include "sheetflow/app/run_folder.hpp"
#include "sheetflow/app/threads_option.hpp"
#include "sheetflow/io/binary_stream.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/checkpoint.hpp"
#include "sheetflow/io/sheet_flow_writer.hpp"
#include "sheetflow/io/state_file.hpp"
#include "sheetflow/protocols/sheet_flow.hpp"
#include "sheetflow/scene/scene_builder.hpp"

namespace sheetflow::app {

namespace {

// Set by SIGINT / SIGTERM: the run stops at its next output time with a checkpoint.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void request_stop(int signal) { g_stop_signal = signal; }

struct Args {
  std::string case_file, output;
  bool overwrite = false, quiet = false, no_plot = false;
  double stop_at_s = 0.0;
  double checkpoint_minutes = 10.0;
  int threads = 1;
};

std::string shape_name(const CaseSpec& spec) {
  std::string name;
  for (const auto& g : spec.grains) {
    const std::string n = g.shape == ShapeKind::sphere ? "spheres" : "composites";
    if (name.find(n) == std::string::npos) name += (name.empty() ? "" : "+") + n;
  }
  return name.empty() ? "none" : name;
}

int run(const Args& a) {
  namespace fs = std::filesystem;
  CaseSpec spec = read_case_file(a.case_file);
  if (!spec.sheet_flow)
    throw CaseError(a.case_file + ": no [sheet_flow] table; this command needs one (see examples/king1991/)");
  if (!a.output.empty()) spec.output.directory = a.output;
  World world = build_world(spec);
  std::size_t mobile = 0, fixed = 0;
  for (std::size_t i = 0; i < world.bodies.size(); ++i) (world.bodies.frozen(i) ? fixed : mobile)++;
  EngineSetup setup;
  const int threads = resolve_threads(a.threads);
  auto sim = make_simulation(spec, std::move(world), &setup, threads);
  const fs::path dir = prepare_run_folder(spec.output.directory, write_case_toml(spec), a.overwrite);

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
                 "then %zu periods of %.4g s (first %zu not scored); %d thread(s)\n",
                 spec.title.c_str(), mobile, shape_name(spec).c_str(), fixed, spec.domain.bed_slope, setup.time_step.dt,
                 setup.time_step.steps_per_contact(), s.settle_s, s.periods, s.period_s, s.discarded_periods, threads);
  // A checkpoint left by an interrupted run of this case (the folder holds this case: prepare_run_folder
  // checked it) is continued; --overwrite starts again.
  const fs::path checkpoint = dir / "checkpoint.bin";
  if (a.overwrite) fs::remove(checkpoint);
  std::optional<SheetFlowState> resume;
  std::unique_ptr<SheetFlowWriter> writer;
  if (fs::exists(checkpoint)) {
    BinaryIn blob(read_checkpoint(checkpoint.string(), *sim), checkpoint.string());
    std::string state, sizes;
    blob.get(state);
    blob.get(sizes);
    resume = SheetFlowState::decode(state);
    writer = std::make_unique<SheetFlowWriter>(dir.string(), sizes);
    if (!a.quiet)
      std::fprintf(stderr, "  continuing from %s at t = %.4g s\n", checkpoint.c_str(), sim->world().time);
  } else {
    writer = std::make_unique<SheetFlowWriter>(dir.string());
  }
  SheetFlowControl control;
  control.resume = resume ? &*resume : nullptr;
  control.stop_at_s = a.stop_at_s;
  control.checkpoint_every_s = 60.0 * a.checkpoint_minutes;
  control.stop_requested = []() { return g_stop_signal != 0; };
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  control.checkpoint = [&](const SheetFlowState& st) {
    BinaryOut blob;
    blob.put(st.encode());
    blob.put(writer->sizes());
    write_checkpoint(checkpoint.string(), *sim, blob.bytes());
  };
  Progress progress("sheet-flow", total_s, a.quiet);
  SheetFlowResult r;
  try {
    r = run_sheet_flow(*sim, s, *writer, &progress, control);
  } catch (...) {
    write_state_file((dir / "failed_state.csv").string(), sim->world());
    throw;
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!r.finished) {
    if (g_stop_signal) std::cerr << "sheetflow: stopped by signal " << g_stop_signal << "\n";
    std::cout << "stopped at t = " << sim->world().time << " s with a checkpoint (" << checkpoint.string()
              << "); run the same command again to continue\n";
    return g_stop_signal ? 128 + g_stop_signal : 0;  // a stop asked for by --stop-at-s is a success
  }
  writer->finish();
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
  std::cout << "results: " << dir.string()
            << "/ (flux.csv, cycles.csv, profiles.csv, summary.json, final_state.csv, flux.png, profiles.png)\n";
  return 0;
}

}  // namespace

void add_sheet_flow_command(CLI::App& cli) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = cli.add_subcommand("sheet-flow", "Sheet flow under waves: transport per half cycle (King's tunnel)");
  sub->add_option("case", args->case_file, "Case file (TOML) with [fluid] and [sheet_flow] tables")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "Output folder (overrides output.directory)");
  sub->add_flag("--overwrite", args->overwrite, "Replace an output folder that holds a different case");
  sub->add_flag("--no-plot", args->no_plot, "Do not draw flux.png and profiles.png");
  add_threads_option(sub, args->threads);
  sub->add_flag("-q,--quiet", args->quiet, "No progress output");
  sub->add_option("--stop-at-s", args->stop_at_s,
                  "Stop after this much simulated time (s, from the run's start) with a checkpoint; rerun to continue")
      ->check(CLI::PositiveNumber);
  sub->add_option("--checkpoint-minutes", args->checkpoint_minutes,
                  "Wall-clock minutes between checkpoints (checkpoint.bin; a rerun continues from it)")
      ->check(CLI::PositiveNumber);
  sub->callback([args]() {
    if (const int code = run(*args); code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace sheetflow::app
