// The case files of examples/: each parses, each key carries a comment, and the restart example reads
// the final state that the settling example writes where its comments say.
#include <gtest/gtest.h>

#include <cctype>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "sheetflow_binary.hpp"
#include "sheetflow/io/case_reader.hpp"

namespace sheetflow {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::TempFolder;
using testing::write_text;

const fs::path examples_dir = fs::path(SHEETFLOW_SOURCE_DIR) / "examples";

std::vector<fs::path> example_cases() {
  std::vector<fs::path> cases;
  for (const auto& e : fs::recursive_directory_iterator(examples_dir))
    if (e.is_regular_file() && e.path().extension() == ".toml") cases.push_back(e.path());
  std::sort(cases.begin(), cases.end());
  return cases;
}

int run_in(const fs::path& dir, const std::string& args, std::string* err = nullptr) {
  const testing::RunResult r = testing::sheetflow_in(dir, args);
  if (err) *err = r.err;
  return r.exit_code;
}

// `text` with the value of the first `duration_s = ...` replaced.
std::string with_duration(const std::string& text, const std::string& seconds) {
  const std::string key = "duration_s = ";
  const auto at = text.find(key);
  if (at == std::string::npos) {
    // No duration given (the default 0.1 s applies): set one in the [time] table, or add the table.
    const auto time = text.find("\n[time]\n");
    if (time == std::string::npos) return text + "\n[time]\nduration_s = " + seconds + "\n";
    return text.substr(0, time + 8) + "duration_s = " + seconds + "\n" + text.substr(time + 8);
  }
  const auto value = at + key.size();
  const auto end = text.find_first_not_of("0123456789.eE+-", value);
  return text.substr(0, value) + seconds + (end == std::string::npos ? "" : text.substr(end));
}

// A line that assigns a key: optional indent, a bare key, optional blanks, '='.
bool is_key_line(const std::string& line) {
  std::size_t i = line.find_first_not_of(" \t");
  const std::size_t start = i;
  while (i < line.size() && (std::isalnum(static_cast<unsigned char>(line[i])) || line[i] == '_')) ++i;
  if (i == start || start == std::string::npos) return false;
  i = line.find_first_not_of(" \t", i);
  return i != std::string::npos && line[i] == '=';
}

TEST(Examples, TheThreeDocumentedExamplesExist) {
  for (const char* name :
       {"dry/sphere_bed_settling.toml", "dry/mixed_shapes_polydisperse.toml", "dry/restart_from_settled.toml"})
    EXPECT_TRUE(fs::is_regular_file(examples_dir / name)) << name;
}

TEST(Examples, EveryExampleCaseParsesOrOnlyLacksItsInitialState) {
  const auto cases = example_cases();
  ASSERT_GE(cases.size(), 3u);
  for (const fs::path& p : cases) {
    try {
      const CaseSpec c = read_case_file(p.string());
      EXPECT_FALSE(c.grains.empty() && c.initial_state_file.empty() && !c.fluid) << p;  // a fluid may run alone
    } catch (const CaseError& e) {
      // Only a state file that no run has written yet is allowed to be missing.
      const std::string m = e.what();
      EXPECT_NE(m.find("`initial_state.file`"), std::string::npos) << p << ": " << m;
      EXPECT_NE(m.find("no state file"), std::string::npos) << p << ": " << m;
      EXPECT_NE(m.find("final_state.csv"), std::string::npos) << p << ": " << m;
    }
  }
}

TEST(Examples, EveryKeyOfEveryExampleHasAComment) {
  for (const fs::path& p : example_cases()) {
    std::istringstream in(read_text(p));
    std::string line, previous;
    for (int n = 1; std::getline(in, line); ++n) {
      if (is_key_line(line)) {
        const bool commented = line.find('#') != std::string::npos || previous.rfind("#", 0) == 0;
        EXPECT_TRUE(commented) << p.filename() << ":" << n << ": " << line;
      }
      previous = line;
    }
  }
}

TEST(Examples, RestartExampleStartsFromTheSettlingExamplesFinalState) {
  // The examples' layout in a scratch checkout: examples/dry/ and runs/ side by side, run from its root.
  TempFolder tmp;
  fs::create_directories(tmp.path() / "examples" / "dry");
  const fs::path settle = tmp.path() / "examples" / "dry" / "sphere_bed_settling.toml";
  const fs::path restart = tmp.path() / "examples" / "dry" / "restart_from_settled.toml";
  write_text(settle, with_duration(read_text(examples_dir / "dry" / "sphere_bed_settling.toml"), "0.005"));
  write_text(restart, with_duration(read_text(examples_dir / "dry" / "restart_from_settled.toml"), "0.002"));
  try {
    read_case_file(restart.string());
    FAIL() << "the restart example parsed before its state file was written";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("runs/sphere_bed_settling/final_state.csv"), std::string::npos) << e.what();
  }
  std::string err;
  ASSERT_EQ(run_in(tmp.path(), "run -q examples/dry/sphere_bed_settling.toml", &err), 0) << err;
  const CaseSpec c = read_case_file(restart.string());
  EXPECT_EQ(fs::path(c.initial_state_file), tmp.path() / "runs" / "sphere_bed_settling" / "final_state.csv");
  ASSERT_EQ(run_in(tmp.path(), "run -q examples/dry/restart_from_settled.toml", &err), 0) << err;
  EXPECT_TRUE(fs::is_regular_file(tmp.path() / "runs" / "restart_from_settled" / "final_state.csv"));
}

TEST(Examples, EveryExampleRunsBriefly) {
  TempFolder tmp;
  for (const fs::path& p : example_cases()) {
    const std::string text = read_text(p);
    if (text.find("[initial_state]") != std::string::npos) continue;  // run by the test above
    const fs::path copy = tmp.path() / p.filename();
    write_text(copy, with_duration(text, "0.001"));
    std::string err;
    EXPECT_EQ(run_in(tmp.path(), "run -q '" + copy.filename().string() + "'", &err), 0) << p << ": " << err;
  }
}

}  // namespace
}  // namespace sheetflow
