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
#include "sheetflow/app/threads_option.hpp"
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

struct RunArgs {
  std::string case_file;
  std::string output;
  bool overwrite = false;
  bool quiet = false;
  bool print_default = false;
  int threads = 1;
};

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

int run(const RunArgs& a) {
  if (a.print_default) {
    std::cout << kDefaultCaseToml;
    return 0;
  }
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
  auto sim = make_simulation(spec, std::move(world), &setup, resolve_threads(a.threads));
  const std::filesystem::path dir = prepare_run_folder(spec.output.directory, resolved, a.overwrite);
  if (!a.quiet && mobile == 0) {
    std::fprintf(stderr, "%s\n  no mobile body (%zu fixed): the fluid alone; dt = %.4g s; %.4g s to simulate\n",
                 spec.title.c_str(), fixed, setup.time_step.dt, spec.time.duration_s);
  } else if (!a.quiet) {
    std::fprintf(stderr,
                 "%s\n  %zu mobile bodies, %zu fixed, %zu balls; dt = %.4g s = t_c/%.1f (contact duration t_c = %.4g s "
                 "of the lightest pair, m* = %.4g kg); %.4g s to simulate\n",
                 spec.title.c_str(), mobile, fixed, sim->world().balls.size(), setup.time_step.dt,
                 setup.time_step.steps_per_contact(), setup.time_step.contact_duration, setup.lightest_pair_mass_kg,
                 spec.time.duration_s);
  }
  TimeSeriesWriter series((dir / "timeseries.csv").string());
  std::vector<Observer*> observers{&series};
  std::optional<FluidWriter> fluid;
  if (sim->fluid()) {
    fluid.emplace((dir / "fluid_profiles.csv").string(), (dir / "fluid_series.csv").string());
    observers.push_back(&*fluid);
  }
  Progress progress("run", spec.time.duration_s, a.quiet);
  TimedRunResult result;
  try {
    result = run_for_duration(*sim, spec.time.duration_s, spec.output.interval_s, observers, &progress);
  } catch (...) {
    // Kept for diagnosis under another name: a state with NaN in it is not a valid initial state.
    write_state_file((dir / "failed_state.csv").string(), sim->world());
    throw;
  }
  write_state_file((dir / "final_state.csv").string(), sim->world());
  write_text_atomically(dir / "summary.json", summary_json(spec, *sim, setup, result, mobile, fixed));
  if (!a.quiet) {
    std::fprintf(stderr, "done: %llu steps in %.1f s (%.3g body-steps/s)\n",
                 static_cast<unsigned long long>(result.steps), result.wall_seconds,
                 static_cast<double>(result.steps * sim->world().bodies.size()) / std::max(1e-9, result.wall_seconds));
  }
  std::cout << "results: " << dir.string() << "/ (case.resolved.toml, timeseries.csv, final_state.csv, summary.json"
            << (fluid ? ", fluid_profiles.csv, fluid_series.csv" : "") << ")\n";
  return 0;
}

}  // namespace

void add_run_command(CLI::App& cli) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = cli.add_subcommand("run", "Run a case: grains, with or without a fluid, or the fluid alone (the built-in default case when CASE is omitted)");
  sub->add_option("case", args->case_file, "Case file (TOML)")->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "Output folder (overrides output.directory)");
  sub->add_flag("--overwrite", args->overwrite, "Replace an output folder that holds a different run");
  sub->add_flag("-q,--quiet", args->quiet, "No progress output");
  sub->add_flag("--print-default", args->print_default, "Print the built-in default case and exit");
  add_threads_option(sub, args->threads);
  sub->callback([args]() {
    const int rc = run(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace sheetflow::app
