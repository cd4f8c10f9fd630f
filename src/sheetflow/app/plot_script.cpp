// Plot-script runner: tools/ is found beside the executable's source tree or via SHEETFLOW_TOOLS.
#include "sheetflow/app/plot_script.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <optional>

namespace sheetflow::app {

namespace {

// The shell command running tools/SCRIPT ARGS, or nothing (with the reason in `why`) if the script is missing
// or an argument cannot be quoted.
std::optional<std::string> script_command(const std::string& script, const std::vector<std::string>& args,
                                          std::string& why) {
  namespace fs = std::filesystem;
  const char* env = std::getenv("SHEETFLOW_TOOLS");
  const fs::path tools = env ? fs::path(env) : fs::path(SHEETFLOW_SOURCE_DIR) / "tools";
  const fs::path path = tools / script;
  if (!fs::exists(path)) {
    why = path.string() + " not found (set SHEETFLOW_TOOLS to the tools/ folder)";
    return std::nullopt;
  }
  std::string cmd = std::string("'") + plot_python() + "' '" + path.string() + "'";
  for (const auto& a : args) {
    if (a.find('\'') != std::string::npos) {
      why = "argument " + a + " holds a quote";
      return std::nullopt;
    }
    cmd += " '" + a + "'";
  }
  return cmd;
}

}  // namespace

std::string plot_python() {
  if (const char* env = std::getenv("SHEETFLOW_PYTHON"); env && *env) return env;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

bool plot_python_imports(const std::vector<std::string>& modules) {
  std::string code = "import sys";
  for (const auto& m : modules) code += ", " + m;
  const std::string cmd = std::string("'") + plot_python() + "' -c '" + code + "' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

bool run_plot_script(const std::string& script, const std::filesystem::path& run_dir) {
  return run_plot_script(script, std::vector<std::string>{run_dir.string()});
}

bool run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  std::string why;
  const auto cmd = script_command(script, args, why);
  if (!cmd) {
    std::fprintf(stderr, "plot skipped: %s\n", why.c_str());
    return false;
  }
  if (std::system(cmd->c_str()) != 0) {
    std::fprintf(stderr, "plot failed: %s (the results are written; rerun it by hand)\n", cmd->c_str());
    return false;
  }
  return true;
}

PlotScriptOutcome run_plot_script_collecting(const std::string& script, const std::vector<std::string>& args) {
  PlotScriptOutcome outcome;
  const auto cmd = script_command(script, args, outcome.failure);
  if (!cmd) return outcome;
  std::fflush(stdout);
  FILE* pipe = ::popen(cmd->c_str(), "r");
  if (!pipe) {
    outcome.failure = "cannot start " + *cmd;
    return outcome;
  }
  // A figure ("plot: PATH") or the table beside it ("table: PATH"): both are files the script wrote.
  const std::string tag = "plot: ", table_tag = "table: ";
  std::string line;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) {
    line += buffer;
    if (line.back() != '\n') continue;
    line.pop_back();
    if (line.rfind(tag, 0) == 0)
      outcome.figures.emplace_back(line.substr(tag.size()));
    else if (line.rfind(table_tag, 0) == 0)
      outcome.figures.emplace_back(line.substr(table_tag.size()));
    else
      std::printf("%s\n", line.c_str());
    line.clear();
  }
  if (!line.empty()) std::printf("%s\n", line.c_str());
  const int status = ::pclose(pipe);
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    outcome.failure = *cmd + " failed" +
                      (status != -1 && WIFEXITED(status) ? " (exit status " + std::to_string(WEXITSTATUS(status)) + ")"
                                                         : std::string());
    return outcome;
  }
  outcome.ok = true;
  return outcome;
}

}  // namespace sheetflow::app
