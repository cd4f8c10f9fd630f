// Run-folder preparation and the same-case check.
#include "sheetflow/app/run_folder.hpp"

#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "sheetflow/io/atomic_file.hpp"
#include "sheetflow/io/case_reader.hpp"

namespace sheetflow::app {

namespace {

// The resolved case without its comment lines (which name the program version) and without
// output.directory (a run folder copied or moved elsewhere still holds the same case).
std::string case_body(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind('#', 0) != 0 && line.rfind("directory = ", 0) != 0) out += line + "\n";
  return out;
}

}  // namespace

// Whether an earlier resolved case describes the same run. Read back through the current reader first, so
// that a key added since (with its default) does not make an unfinished run of the same case "different".
bool same_case(const std::string& previous, const std::string& resolved) {
  if (case_body(previous) == case_body(resolved)) return true;
  try {
    return case_body(write_case_toml(read_case_text(previous, "case.resolved.toml"))) == case_body(resolved);
  } catch (const std::exception&) {
    return false;  // a key since removed or renamed: not provably the same case
  }
}

void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  write_file_atomically(path.string(), text);
}

std::filesystem::path prepare_run_folder(const std::string& dir, const std::string& resolved, bool overwrite,
                                         bool* replaced_other) {
  if (replaced_other) *replaced_other = false;
  namespace fs = std::filesystem;
  const fs::path p(dir);
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw std::runtime_error("output folder " + dir + " cannot be created: " + ec.message());
  const fs::path previous = p / "case.resolved.toml";
  if (fs::exists(previous)) {
    std::ifstream in(previous);
    std::ostringstream old;
    old << in.rdbuf();
    if (!same_case(old.str(), resolved)) {
      if (!overwrite)
        throw std::runtime_error("output folder " + dir +
                                 " already holds a run of a different case; choose another folder with --output, "
                                 "or pass --overwrite to replace it");
      if (replaced_other) *replaced_other = true;
    }
  }
  // Left by a run killed while writing (a whole-file replacement, or a snapshot file being rebuilt on
  // resume): never results. One run writes a folder at a time.
  for (const auto& e : fs::directory_iterator(p, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos || name.ends_with(".partial.resume")) fs::remove(e.path(), ec);
  }
  try {
    write_text_atomically(previous, resolved);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("output folder " + dir + " is not writable: " + e.what());
  }
  return p;
}

void report_failed_run(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::cerr << "sheetflow: the run stopped; " << dir.string()
            << "/ keeps the outputs written so far (unfinished files end in .partial), failed_state.csv (the state "
               "at the stop)";
  if (fs::exists(dir / "checkpoint.bin"))
    std::cerr << " and checkpoint.bin (the last state that passed the run-time guards)";
  std::cerr << ".\n";
}

void restart_snapshots(SnapshotWriter::Resume& resume, double t_s, bool quiet) {
  if (!quiet)
    std::cerr << "  --restart-snapshots: a new snapshots.h5 from t = " << t_s << " s; the "
              << resume.frames << " frames before it are not kept\n";
  resume.frames = 0;
}

}  // namespace sheetflow::app
