// `sheetflow plot RUN_DIR`: the standard figures of a run folder, drawn by the shipped scripts in tools/
// (docs/PLOTS.md). The folder's documented files, finished or still growing as NAME.partial, say which.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sheetflow/app/commands.hpp"
#include "sheetflow/app/plot_script.hpp"

namespace sheetflow::app {

namespace {

namespace fs = std::filesystem;

struct Args {
  std::string run_dir, only;
  long long frame = -1;
  bool frame_given = false;
};

// A documented result file of the folder, finished (`name`) or unfinished (`name.partial`).
bool holds(const fs::path& dir, const std::string& name) {
  return fs::is_regular_file(dir / name) || fs::is_regular_file(dir / (name + ".partial"));
}

// A critical-angle folder whose sweep has not finished yet: repeats/ holds finished repeats' rows.
bool holds_repeat_rows(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir / "repeats", ec)) return false;
  for (const auto& e : fs::directory_iterator(dir / "repeats", ec)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".csv" && name.find(".holds.") == std::string::npos) return true;
  }
  return false;
}

// A sweep folder of critical-angle cases (`sheetflow sweep`): its sweep.csv holds every repeat's row.
bool holds_critical_angle_sweep(const fs::path& dir) {
  std::ifstream in(dir / "sweep.csv");
  std::string header;
  return std::getline(in, header) && header.find(",critical_angle_deg,") != std::string::npos;
}

// One kind of result: the script that draws it, the figures it draws (file names without .png) and the
// python modules it needs besides matplotlib and numpy.
struct Plotter {
  std::string script;
  std::vector<std::string> figures;
  std::vector<std::string> modules;
  bool (*recognises)(const fs::path& dir);
};

const std::vector<Plotter>& plotters() {
  static const std::vector<Plotter> all{
      {"plot_sheet_flow.py",
       {"flux", "profiles"},
       {},
       [](const fs::path& d) { return holds(d, "flux.csv") || holds(d, "cycles.csv") || holds(d, "profiles.csv"); }},
      {"plot_critical_angle.py",
       {"figure3"},
       {},
       [](const fs::path& d) {
         return fs::is_regular_file(d / "critical_angle.csv") || holds_repeat_rows(d) || holds_critical_angle_sweep(d);
       }},
      {"plot_run.py",
       {"timeseries", "bed", "fluid"},
       {},
       [](const fs::path& d) {
         return holds(d, "timeseries.csv") || holds(d, "fluid_series.csv") || holds(d, "fluid_profiles.csv");
       }},
      {"plot_snapshot.py", {"snapshot"}, {"h5py"}, [](const fs::path& d) { return holds(d, "snapshots.h5"); }},
  };
  return all;
}

std::string known_figures() {
  std::string s;
  for (const auto& p : plotters())
    for (const auto& f : p.figures) s += (s.empty() ? "" : ", ") + f;
  return s;
}

bool draws(const Plotter& p, const std::string& figure) {
  for (const auto& f : p.figures)
    if (f == figure) return true;
  return false;
}

void plot(const Args& a) {
  const fs::path dir = fs::absolute(a.run_dir).lexically_normal();
  if (!fs::is_directory(dir)) throw std::runtime_error(a.run_dir + ": no such folder");
  std::string only = a.only;
  if (only.size() > 4 && only.ends_with(".png")) only.resize(only.size() - 4);
  if (!only.empty()) {
    bool known = false;
    for (const auto& p : plotters()) known = known || draws(p, only);
    if (!known)
      throw std::runtime_error("--only " + a.only + ": no such figure (the figures: " + known_figures() + ")");
  }

  std::vector<const Plotter*> chosen;
  for (const auto& p : plotters())
    if (p.recognises(dir) && (only.empty() || draws(p, only))) chosen.push_back(&p);
  if (chosen.empty()) {
    if (!only.empty())
      throw std::runtime_error(a.run_dir + " holds none of the files " + only + ".png is drawn from (docs/PLOTS.md)");
    throw std::runtime_error(a.run_dir +
                             " holds no result files to plot: none of flux.csv, cycles.csv, profiles.csv "
                             "(sheet-flow), critical_angle.csv or repeats/ (critical-angle), sweep.csv "
                             "(critical-angle sweep), timeseries.csv, fluid_series.csv, fluid_profiles.csv (run), "
                             "snapshots.h5, nor their .partial");
  }
  if (a.frame_given) {
    bool snapshots = false;
    for (const Plotter* p : chosen) snapshots = snapshots || draws(*p, "snapshot");
    if (!snapshots) throw std::runtime_error("--frame: " + a.run_dir + " holds no snapshots.h5");
  }

  std::vector<std::string> modules{"matplotlib", "numpy"};
  for (const Plotter* p : chosen) modules.insert(modules.end(), p->modules.begin(), p->modules.end());
  for (const auto& m : modules)
    if (!plot_python_imports({m}))
      throw std::runtime_error(plot_python() + " cannot import " + m + ": the figures need python3 with " + m +
                               " (Debian: apt-get install python3-" + m +
                               "; another interpreter: set SHEETFLOW_PYTHON)");

  std::vector<std::string> failures;
  std::size_t written = 0;
  for (const Plotter* p : chosen) {
    std::vector<std::string> args{dir.string()};
    if (!only.empty() && p->figures.size() > 1) args.insert(args.end(), {"--only", only});
    if (a.frame_given && draws(*p, "snapshot")) args.insert(args.end(), {"--frame", std::to_string(a.frame)});
    const PlotScriptOutcome out = run_plot_script_collecting(p->script, args);
    for (const fs::path& f : out.figures) {
      const fs::path figure = fs::absolute(f).lexically_normal();
      if (fs::is_regular_file(figure)) {
        std::cout << figure.string() << '\n';
        ++written;
      } else {
        failures.push_back(p->script + " reported " + figure.string() + " but did not write it");
      }
    }
    if (!out.ok) failures.push_back(out.failure);
  }
  std::cout.flush();
  if (!failures.empty()) {
    std::string message = "plotting " + a.run_dir + " failed:";
    for (const auto& f : failures) message += "\n  " + f;
    throw std::runtime_error(message);
  }
  if (written == 0) throw std::runtime_error("no figure written for " + a.run_dir + " (see the notes above)");
}

}  // namespace

void add_plot_command(CLI::App& cli) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = cli.add_subcommand(
      "plot",
      "Draw the standard figures of a run folder (sheet-flow, critical-angle, run, snapshots.h5), finished or "
      "unfinished (.partial files); prints the path of each figure (and table) written");
  sub->add_option("run_dir", args->run_dir,
                  "Run folder written by sheetflow run, sheet-flow or critical-angle, or a sweep folder of "
                  "critical-angle cases")
      ->required();
  sub->add_option("--only", args->only,
                  "Draw one figure: timeseries, bed, fluid, flux, profiles, figure3 or snapshot (docs/PLOTS.md)");
  CLI::Option* frame = sub->add_option("--frame", args->frame,
                                       "Frame of snapshots.h5 for snapshot.png (0 = first, -1 = last; default last)");
  sub->callback([args, frame]() {
    args->frame_given = frame->count() > 0;
    plot(*args);
  });
}

}  // namespace sheetflow::app
