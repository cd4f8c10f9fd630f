// Runs the built `sheetflow shape` command and checks its JSON against the library and its refusals (SPEC §1).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "sheetflow/shape/composite_shape.hpp"

namespace sheetflow {
namespace {

struct CommandResult {
  int exit_code;
  std::string output;  // stdout and stderr together
};

CommandResult run_sheetflow(const std::string& arguments) {
  const std::string command = std::string("'") + SHEETFLOW_BINARY + "' " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed for: " + command};
  std::string output;
  char buffer[4096];
  std::size_t read = 0;
  while ((read = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, read);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// The numbers after "key": in a flat JSON object (one number, or an array of numbers).
std::vector<double> json_numbers(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\":";
  const std::size_t at = json.find(quoted);
  if (at == std::string::npos) return {};
  const char* cursor = json.c_str() + at + quoted.size();
  while (*cursor == ' ') ++cursor;
  const bool is_array = *cursor == '[';
  if (is_array) ++cursor;
  std::vector<double> numbers;
  for (;;) {
    char* end = nullptr;
    const double value = std::strtod(cursor, &end);
    if (end == cursor) break;
    numbers.push_back(value);
    cursor = end;
    while (*cursor == ' ') ++cursor;
    if (!is_array || *cursor != ',') break;
    ++cursor;
  }
  return numbers;
}

double json_number(const std::string& json, const std::string& key) {
  const std::vector<double> numbers = json_numbers(json, key);
  EXPECT_EQ(numbers.size(), 1u) << "key " << key << " in\n" << json;
  return numbers.empty() ? std::nan("") : numbers.front();
}

void expect_relative(double value, double expected, const char* what) {
  EXPECT_NEAR(value, expected, 1e-15 * std::abs(expected) + 1e-300) << what;
}

void expect_json_matches_library(const std::string& json, const CompositeShape& grain, double density) {
  const Vec3 inertia = grain.inertia_cm(density);
  const ShapeFactors factors = grain.shape_factors();
  expect_relative(json_number(json, "gamma1"), grain.gamma1(), "gamma1");
  expect_relative(json_number(json, "volume"), grain.volume(), "volume");
  expect_relative(json_number(json, "z_cm"), grain.z_cm(), "z_cm");
  const std::vector<double> inertia_cm = json_numbers(json, "inertia_cm");
  ASSERT_EQ(inertia_cm.size(), 3u) << json;
  expect_relative(inertia_cm[0], inertia.x, "I'1");
  expect_relative(inertia_cm[1], inertia.y, "I'2");
  expect_relative(inertia_cm[2], inertia.z, "I'3");
  expect_relative(json_number(json, "length"), grain.length(), "length");
  expect_relative(json_number(json, "width"), grain.width(), "width");
  expect_relative(json_number(json, "d_n"), grain.equivalent_diameter(), "d_n");
  expect_relative(json_number(json, "corey"), factors.corey, "corey");
  expect_relative(json_number(json, "mps"), factors.mps, "mps");
  expect_relative(json_number(json, "wadell_operational"), factors.wadell_operational, "wadell_operational");
  expect_relative(json_number(json, "wadell_true"), factors.wadell_true, "wadell_true");
  expect_relative(json_number(json, "krumbein"), factors.krumbein, "krumbein");
  expect_relative(json_number(json, "mass"), grain.mass(density), "mass");
}

TEST(ShapeCommand, JsonForTheBeachSandGrainMatchesTheLibraryAtFullPrecision) {
  const CommandResult result = run_sheetflow("shape --r1 2.5e-3 --r2 1.25e-3 --gamma2 0.625pi --json");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::size_t open = result.output.find_first_not_of(" \n");
  const std::size_t close = result.output.find_last_not_of(" \n");
  ASSERT_NE(open, std::string::npos);
  EXPECT_EQ(result.output[open], '{') << result.output;
  EXPECT_EQ(result.output[close], '}') << result.output;
  EXPECT_EQ(result.output.find("nan"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("inf"), std::string::npos) << result.output;
  const CompositeShape grain(2.5e-3, 1.25e-3, 5.0 * std::numbers::pi / 8.0);
  expect_relative(json_number(result.output, "density"), 2650.0, "default density");
  expect_json_matches_library(result.output, grain, 2650.0);
}

TEST(ShapeCommand, SizingByEquivalentDiameterGivesTheSphereVolume) {
  const CommandResult result = run_sheetflow("shape --d-n 1.1e-3 --ratio 0.5 --gamma2 5pi/8 --density 1000 --json");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const CompositeShape grain = CompositeShape::with_equivalent_diameter(1.1e-3, 0.5, 5.0 * std::numbers::pi / 8.0);
  expect_json_matches_library(result.output, grain, 1000.0);
  EXPECT_NEAR(json_number(result.output, "d_n"), 1.1e-3, 1e-17);
}

TEST(ShapeCommand, HumanOutputStatesUnits) {
  const CommandResult result = run_sheetflow("shape --r1 1 --r2 0.5 --gamma2 0.625pi --density 1");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (const char* fragment : {"deg", "m^3", "kg m^2", "Corey", "Krumbein", "Wadell", "kg\n"}) {
    EXPECT_NE(result.output.find(fragment), std::string::npos) << fragment << " missing in\n" << result.output;
  }
}

TEST(ShapeCommand, SecondBallLargerThanTheFirstIsRefusedNamingR2) {
  const CommandResult result = run_sheetflow("shape --r2 2 --r1 1 --gamma2 0.5");
  EXPECT_NE(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("r2"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("error"), std::string::npos) << result.output;
}

TEST(ShapeCommand, MalformedAngleAndMissingSizeAreRefused) {
  const CommandResult bad_angle = run_sheetflow("shape --r1 1 --r2 0.5 --gamma2 -");
  EXPECT_NE(bad_angle.exit_code, 0) << bad_angle.output;
  EXPECT_NE(bad_angle.output.find("angle"), std::string::npos) << bad_angle.output;
  const CommandResult no_size = run_sheetflow("shape --gamma2 pi");
  EXPECT_NE(no_size.exit_code, 0) << no_size.output;
  EXPECT_NE(no_size.output.find("--r1"), std::string::npos) << no_size.output;
  const CommandResult out_of_range = run_sheetflow("shape --r1 1 --r2 0.5 --gamma2 1.1pi");
  EXPECT_NE(out_of_range.exit_code, 0) << out_of_range.output;
  EXPECT_NE(out_of_range.output.find("gamma2"), std::string::npos) << out_of_range.output;
}

}  // namespace
}  // namespace sheetflow
