// `sheetflow run [CASE.toml]`: a dry DEM run of a case file (or of the built-in default case).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <vector>

#include "sheetflow/app/commands.hpp"
#include "sheetflow/app/default_case.hpp"
#include "sheetflow/app/run_folder.hpp"
#include "sheetflow/app/run_options.hpp"
#include "sheetflow/app/stop_signal.hpp"
#include "sheetflow/app/threads_option.hpp"
#include "sheetflow/io/atomic_file.hpp"
#include "sheetflow/io/binary_stream.hpp"
#include "sheetflow/io/checkpoint.hpp"
#include "sheetflow/io/snapshot_writer.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/fluid_writer.hpp"
#include "sheetflow/io/json_text.hpp"
#include "sheetflow/io/progress.hpp"
#include "sheetflow/io/state_file.hpp"
#include "sheetflow/io/time_series_writer.hpp"
#include "sheetflow/protocols/timed_run.hpp"
#include "sheetflow/scene/scene_builder.hpp"

namespace sheetflow::app {

namespace {

namespace fs = std::filesystem;

// The Hertz law's contact duration depends on the impact speed it was taken at: said in the header.
std::string hertz_text(const MaterialSpec& m) {
  if (m.law != ContactLawKind::hertz_mindlin) return "";
  std::ostringstream t;
  t << ", Hertz-Mindlin at a normal impact of " << m.hertz.impact_speed << " m/s";
  return t.str();
}


std::string summary_json(const CaseSpec& spec, const Simulation& sim, const EngineSetup& setup,
                         const TimedRunResult& r, std::size_t mobile, std::size_t fixed) {
  const World& w = sim.world();
  const Energies e = sim.energies();
  const double body_steps = static_cast<double>(r.steps) * static_cast<double>(w.bodies.size());
  const double ball_steps = static_cast<double>(r.steps) * static_cast<double>(w.balls.size());
  std::ostringstream o;
  o.precision(10);
  o << "{\n"
    << "  \"title\": " << json_string(spec.title) << ",\n"
    << "  \"mobile_bodies\": " << mobile << ",\n"
    << "  \"fixed_bodies\": " << fixed << ",\n"
    << "  \"balls\": " << w.balls.size() << ",\n"
    << "  \"dt_s\": " << setup.time_step.dt << ",\n"
    << "  \"contact_duration_s\": " << json_number(setup.time_step.contact_duration) << ",\n"
    << "  \"steps_per_contact\": " << json_number(setup.time_step.steps_per_contact()) << ",\n"
    << "  \"steps\": " << r.steps << ",\n"
    << "  \"simulated_time_s\": " << w.time << ",\n"
    << "  \"wall_seconds\": " << r.wall_seconds << ",\n"
    << "  \"body_steps_per_second\": " << (r.wall_seconds > 0 ? body_steps / r.wall_seconds : 0.0) << ",\n"
    << "  \"ball_steps_per_second\": " << (r.wall_seconds > 0 ? ball_steps / r.wall_seconds : 0.0) << ",\n"
    << "  \"final_kinetic_energy_J\": " << e.translational + e.rotational << ",\n"
    << "  \"final_contacts\": " << sim.contact_stats().contacts << ",\n"
    << "  \"final_max_overlap_over_d\": " << sim.contact_stats().max_overlap_ratio << ",\n"
    << "  \"neighbour_rebuilds\": " << sim.neighbours().rebuild_count() << "\n"
    << "}\n";
  return o.str();
}

// The checkpoint's protocol blob: steps done, then the sizes of the growing outputs.
struct RunPosition {
  std::uint64_t steps = 0, timeseries_bytes = 0;
  FluidWriter::Sizes fluid;
  SnapshotWriter::Resume snapshots;
  std::string encode() const {
    BinaryOut o;
    o.put(steps), o.put(timeseries_bytes), o.put(fluid.profiles), o.put(fluid.series);
    o.put(snapshots.frames), o.put(snapshots.next_time_s);
    return o.bytes();
  }
  static RunPosition decode(const std::string& bytes, const std::string& file) {
    BinaryIn in(bytes, file);
    RunPosition p;
    in.get(p.steps), in.get(p.timeseries_bytes), in.get(p.fluid.profiles), in.get(p.fluid.series);
    in.get(p.snapshots.frames), in.get(p.snapshots.next_time_s);
    if (!in.at_end()) throw std::runtime_error(file + ": run state has trailing bytes (corrupt?)");
    return p;
  }
};

int run(const RunOptions& a) {
  CaseSpec spec;
  if (a.case_file.empty()) {
    std::cerr << "sheetflow run: no case file given; running the built-in default case "
                 "(see it with `sheetflow run --print-default`)\n";
    spec = read_case_text(kDefaultCaseToml, "<built-in default case>");
  } else {
    spec = read_case_file(a.case_file);
  }
  if (!a.output.empty()) spec.output.directory = a.output;
  const std::string resolved = write_case_toml(spec);

  // Build everything before touching the output folder: a case refused here leaves no run folder behind
  // (which would otherwise refuse the corrected case as "a different case").
  World world = build_world(spec);
  std::size_t mobile = 0, fixed = 0;
  for (std::size_t i = 0; i < world.bodies.size(); ++i) (world.bodies.frozen(i) ? fixed : mobile)++;
  EngineSetup setup;
  RunOptions opts = a;
  opts.command = "run";
  opts.threads = resolve_threads(a.threads);
  auto sim = make_simulation(spec, std::move(world), &setup, opts.threads);
  const fs::path dir = prepare_run_folder(spec.output.directory, resolved, a.overwrite);
  const fs::path checkpoint = dir / "checkpoint.bin";
  if (a.overwrite) fs::remove(checkpoint);  // otherwise an interrupted run of this case continues
  write_run_record(dir, opts);
  if (!a.quiet && mobile == 0) {
    std::fprintf(stderr, "%s\n  no mobile body (%zu fixed): the fluid alone; dt = %.4g s; %.4g s to simulate\n",
                 spec.title.c_str(), fixed, setup.time_step.dt, spec.time.duration_s);
  } else if (!a.quiet) {
    std::fprintf(stderr,
                 "%s\n  %zu mobile bodies, %zu fixed, %zu balls; dt = %.4g s = t_c/%.1f (contact duration t_c = %.4g s "
                 "of the lightest pair, m* = %.4g kg%s); %.4g s to simulate; %s\n",
                 spec.title.c_str(), mobile, fixed, sim->world().balls.size(), setup.time_step.dt,
                 setup.time_step.steps_per_contact(), setup.time_step.contact_duration, setup.lightest_pair_mass_kg,
                 hertz_text(spec.material).c_str(), spec.time.duration_s, threads_text(sim->options().threads).c_str());
  }
  std::optional<RunPosition> resume;
  if (fs::exists(checkpoint)) {
    resume = RunPosition::decode(read_checkpoint(checkpoint.string(), *sim), checkpoint.string());
    if (!a.quiet)
      std::fprintf(stderr, "  continuing from %s at t = %.6g s\n", checkpoint.c_str(), sim->world().time);
    if (a.restart_snapshots) restart_snapshots(resume->snapshots, sim->world().time, a.quiet);
  } else if (a.resuming && !a.quiet) {
    std::fprintf(stderr, "  no checkpoint in %s: starting the run from its beginning\n", dir.c_str());
  }
  std::optional<TimeSeriesWriter> series;
  std::optional<FluidWriter> fluid;
  std::optional<SnapshotWriter> snapshots;
  const std::string ts = (dir / "timeseries.csv").string();
  const std::string profiles = (dir / "fluid_profiles.csv").string(), fluid_series = (dir / "fluid_series.csv").string();
  const SnapshotFileInfo info{spec.title, resolved};
  if (resume) series.emplace(ts, resume->timeseries_bytes); else series.emplace(ts);
  std::vector<Observer*> observers{&*series};
  if (sim->fluid()) {
    if (resume) fluid.emplace(profiles, fluid_series, resume->fluid); else fluid.emplace(profiles, fluid_series);
    observers.push_back(&*fluid);
  }
  if (spec.output.snapshot_interval_s > 0.0) {
    const std::string h5 = (dir / "snapshots.h5").string();
    if (resume) snapshots.emplace(h5, *sim, info, spec.output.snapshot_interval_s, resume->snapshots);
    else snapshots.emplace(h5, *sim, info, spec.output.snapshot_interval_s);
    observers.push_back(&*snapshots);
  }
  TimedRunControl control;
  control.resume = resume.has_value();
  control.resume_steps = resume ? resume->steps : 0;
  control.checkpoint_every = {a.checkpoint_steps, 60.0 * a.checkpoint_minutes};
  StopOnSignal stop_on_signal;
  control.stop_at_s = a.stop_at_s;
  control.stop_requested = []() { return StopOnSignal::requested(); };
  control.encode_checkpoint = [&](std::uint64_t steps) {
    RunPosition p;
    p.steps = steps;
    p.timeseries_bytes = series->size();
    if (fluid) p.fluid = fluid->sizes();
    if (snapshots) p.snapshots = snapshots->resume_state();
    return checkpoint_bytes(*sim, p.encode());
  };
  control.save_checkpoint = [&](const std::string& bytes) {
    if (snapshots) snapshots->flush();  // every frame the checkpoint counts is on disk
    write_file_atomically(checkpoint.string(), bytes);
  };
  Progress progress("run", spec.time.duration_s, a.quiet);
  TimedRunResult result;
  try {
    result = run_for_duration(*sim, spec.time.duration_s, spec.output.interval_s, observers, &progress, control);
  } catch (...) {
    // Kept for diagnosis under another name: a state with NaN in it is not a valid initial state.
    write_state_file((dir / "failed_state.csv").string(), sim->world());
    report_failed_run(dir);
    throw;
  }
  if (!result.finished) {
    if (StopOnSignal::requested()) std::cerr << "sheetflow: stopped by signal " << StopOnSignal::signal_number() << "\n";
    std::cout << "stopped at t = " << sim->world().time << " s with a checkpoint (" << checkpoint.string()
              << "); continue with: sheetflow resume " << dir.string() << "\n";
    return StopOnSignal::requested() ? 128 + StopOnSignal::signal_number() : 0;
  }
  write_state_file((dir / "final_state.csv").string(), sim->world());
  write_text_atomically(dir / "summary.json", summary_json(spec, *sim, setup, result, mobile, fixed));
  fs::remove(checkpoint);  // the run is complete
  if (!a.quiet) {
    std::fprintf(stderr, "done: %llu steps in %.1f s (%.3g body-steps/s)\n",
                 static_cast<unsigned long long>(result.steps), result.wall_seconds,
                 static_cast<double>(result.steps * sim->world().bodies.size()) / std::max(1e-9, result.wall_seconds));
  }
  std::cout << "results: " << dir.string() << "/ (case.resolved.toml, timeseries.csv, final_state.csv, summary.json"
            << (fluid ? ", fluid_profiles.csv, fluid_series.csv" : "")
            << (snapshots ? ", snapshots.h5, snapshots.xdmf/.xmf" : "") << ")\n";
  return 0;
}

}  // namespace

int run_case(const RunOptions& o) { return run(o); }

void add_run_command(CLI::App& cli) {
  auto args = std::make_shared<RunOptions>();
  auto print_default = std::make_shared<bool>(false);
  CLI::App* sub = cli.add_subcommand("run", "Run a case: grains, with or without a fluid, or the fluid alone (the built-in default case when CASE is omitted)");
  sub->add_option("case", args->case_file, "Case file (TOML)")->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "Output folder (overrides output.directory)");
  sub->add_flag("--overwrite", args->overwrite, "Replace an output folder that holds a different run");
  sub->add_flag("-q,--quiet", args->quiet, "No progress output");
  sub->add_flag("--print-default", *print_default, "Print the built-in default case and exit");
  add_threads_option(sub, args->threads);
  add_checkpoint_options(sub, *args);
  sub->callback([args, print_default]() {
    if (*print_default) {
      std::cout << kDefaultCaseToml;
      return;
    }
    const int rc = run(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace sheetflow::app
