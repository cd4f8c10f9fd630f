// Entry point of the `sheetflow` command: parses the command line and dispatches to a subcommand.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "sheetflow/app/commands.hpp"
#include "sheetflow/app/threads_option.hpp"

int main(int argc, char** argv) {
  sheetflow::app::spin_waiting_threads_when_asked(argc, argv);
  CLI::App cli{"sheetflow " SHEETFLOW_VERSION
               " - discrete-element model of sheet-flow sediment transport under waves"};
  cli.require_subcommand(1);
  cli.set_version_flag("--version", SHEETFLOW_VERSION);
  sheetflow::app::add_shape_command(cli);
  sheetflow::app::add_run_command(cli);
  sheetflow::app::add_critical_angle_command(cli);
  sheetflow::app::add_sheet_flow_command(cli);
  sheetflow::app::add_report_command(cli);
  sheetflow::app::add_plot_command(cli);
  sheetflow::app::add_resume_command(cli);
  sheetflow::app::add_sweep_command(cli);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "sheetflow: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
