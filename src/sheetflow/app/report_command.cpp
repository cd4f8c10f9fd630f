// `sheetflow report RUN...`: the paper's figures 4 and 5 (and their tables) from finished sheet-flow runs.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

#include "sheetflow/app/commands.hpp"
#include "sheetflow/app/plot_script.hpp"

namespace sheetflow::app {

namespace {

struct Args {
  std::vector<std::string> runs;
  std::string output = "runs/king1991/report";
};

}  // namespace

void add_report_command(CLI::App& cli) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = cli.add_subcommand(
      "report", "Figures 4 and 5 (transport against bed slope; phase-averaged transport) from sheet-flow run folders");
  sub->add_option("runs", args->runs, "Run folders of sheetflow sheet-flow (each with summary.json and flux.csv)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("-o,--output", args->output, "Folder for figure4.png, figure4.csv, figure5.png, figure5.csv");
  sub->callback([args]() {
    std::filesystem::create_directories(args->output);
    std::vector<std::string> a{"-o", args->output};
    a.insert(a.end(), args->runs.begin(), args->runs.end());
    if (!run_plot_script("king_report.py", a)) throw CLI::RuntimeError(1);
    std::cout << "results: " << args->output << "/ (figure4.png, figure4.csv, figure5.png, figure5.csv)\n";
  });
}

}  // namespace sheetflow::app
