// `sheetflow report RUN...`: the paper's figures 4 and 5 (and their tables) from finished sheet-flow runs,
// or from the finished cases of a sheet-flow sweep (`sheetflow report SWEEP_DIR`).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "sheetflow/app/commands.hpp"
#include "sheetflow/app/plot_script.hpp"
#include "sheetflow/io/sweep_table.hpp"

namespace sheetflow::app {

namespace {

struct Args {
  std::vector<std::string> runs;
  std::string output = "runs/king1991/report";
  bool partial = false;  // unfinished runs enter with their scored half cycles so far
};

// Each folder must be a sheet-flow run; an unfinished one (no summary.json yet) only with --partial.
void check_run_folder(const std::string& run, bool partial) {
  namespace fs = std::filesystem;
  const fs::path dir(run);
  if (!fs::is_regular_file(dir / "case.resolved.toml") ||
      (!fs::is_regular_file(dir / "cycles.csv") && !fs::is_regular_file(dir / "cycles.csv.partial")))
    throw std::runtime_error(run + ": not a sheet-flow run folder (it needs case.resolved.toml and cycles.csv, as "
                             "`sheetflow sheet-flow` writes them)");
  if (!partial && !fs::is_regular_file(dir / "summary.json"))
    throw std::runtime_error(run + ": an unfinished run (no summary.json): continue it with `sheetflow resume " + run +
                             "`, or pass --partial to report the scored half cycles it has so far");
}

// The run folders: each sweep folder (it holds sweep.resolved.toml) stands for its finished cases.
std::vector<std::string> run_folders(const std::vector<std::string>& given) {
  std::vector<std::string> runs;
  for (const auto& g : given) {
    if (!std::filesystem::is_regular_file(std::filesystem::path(g) / "sweep.resolved.toml")) {
      runs.push_back(g);
      continue;
    }
    const SweepPlan plan = read_sweep_plan(g);
    if (plan.settings.command != "sheet-flow")
      throw std::runtime_error(g + " is a sweep of `" + plan.settings.command +
                               "` cases; report draws sheet-flow runs");
    const auto done = finished_case_folders(g, plan);
    if (done.empty()) throw std::runtime_error(g + ": no case of the sweep has finished yet");
    for (const auto& d : done) runs.push_back(d.string());
  }
  return runs;
}

}  // namespace

void add_report_command(CLI::App& cli) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = cli.add_subcommand(
      "report", "Figures 4 and 5 (transport against bed slope; phase-averaged transport) from sheet-flow run folders");
  sub->add_option("runs", args->runs,
                  "Run folders of sheetflow sheet-flow (each with summary.json and flux.csv), or sweep folders of "
                  "sheet-flow cases")
      ->required()
      ->check(CLI::ExistingDirectory);
  CLI::Option* output = sub->add_option("-o,--output", args->output,
                                        "Folder for figure4.png, figure4.csv, figure5.png, figure5.csv, runs.csv and empirical.csv "
                                        "(default for one sweep folder: that folder)");
  sub->add_flag("--partial", args->partial,
               "Include unfinished runs with the scored half cycles they have so far (open markers in figure4.png, "
               "finished = 0 in figure4.csv)");
  sub->callback([args, output]() {
    const std::vector<std::string> runs = run_folders(args->runs);
    for (const auto& r : runs) check_run_folder(r, args->partial);
    if (output->count() == 0 && args->runs.size() == 1 && runs != args->runs) args->output = args->runs.front();
    std::filesystem::create_directories(args->output);
    std::vector<std::string> a{"-o", args->output};
    if (args->partial) a.push_back("--partial");
    a.insert(a.end(), runs.begin(), runs.end());
    if (!run_plot_script("king_report.py", a)) throw CLI::RuntimeError(1);
    std::cout << "results: " << args->output
              << "/ (figure4.png, figure4.csv, figure5.png, figure5.csv, runs.csv: a row per run; empirical.csv when a "
                 "flat-bed run is among them)\n";
  });
}

}  // namespace sheetflow::app
