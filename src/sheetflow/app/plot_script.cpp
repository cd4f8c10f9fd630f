// Plot-script runner: tools/ is found beside the executable's source tree or via SHEETFLOW_TOOLS.
#include "sheetflow/app/plot_script.hpp"

#include <cstdio>
#include <cstdlib>

namespace sheetflow::app {

bool run_plot_script(const std::string& script, const std::filesystem::path& run_dir) {
  return run_plot_script(script, std::vector<std::string>{run_dir.string()});
}

bool run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  namespace fs = std::filesystem;
  const char* env = std::getenv("SHEETFLOW_TOOLS");
  const fs::path tools = env ? fs::path(env) : fs::path(SHEETFLOW_SOURCE_DIR) / "tools";
  const fs::path path = tools / script;
  const char* python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if (!fs::exists(path)) {
    std::fprintf(stderr, "plot skipped: %s not found (set SHEETFLOW_TOOLS to the tools/ folder)\n", path.c_str());
    return false;
  }
  std::string cmd = std::string(python) + " '" + path.string() + "'";
  for (const auto& a : args) {
    if (a.find('\'') != std::string::npos) {
      std::fprintf(stderr, "plot skipped: argument %s holds a quote\n", a.c_str());
      return false;
    }
    cmd += " '" + a + "'";
  }
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "plot failed: %s (the results are written; rerun it by hand)\n", cmd.c_str());
    return false;
  }
  return true;
}

}  // namespace sheetflow::app
