// final_state.csv: an exact round trip of box, time and every body field, and refusal of damaged files.
#include "sheetflow/io/state_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sheetflow/shape/composite_shape.hpp"
#include "sheetflow/world/world_builder.hpp"
#include "temp_folder.hpp"

namespace sheetflow {
namespace {

using testing::read_text;
using testing::TempFolder;
using testing::write_text;

// Values with all 17 significant digits in use (thirds, roots), and frozen and mobile bodies of both shapes.
World awkward_world() {
  World w;
  w.box.lo = {-1.0 / 3.0, 0.0, -std::sqrt(2.0) * 1e-3};
  w.box.hi = {0.01 + 1e-19, 0.0123456789012345678, 0.0310000000000000001};
  w.time = 0.123456789012345678;
  const CompositeShape shapes[] = {CompositeShape::sphere(0.00055 / 3.0),
                                   CompositeShape::with_equivalent_diameter(1.1e-3, 0.5, 5.0 * std::numbers::pi / 8.0),
                                   CompositeShape(0.7e-3 / 3.0, 0.2e-3 / 7.0, 2.0)};
  for (int i = 0; i < 9; ++i) {
    BodyInit init;
    init.position = {0.001 * i + 1.0 / 7.0 * 1e-3, 0.002 + std::sqrt(3.0) * 1e-4 * i, -1e-300 + 0.003 / (i + 1)};
    init.orientation = normalized(Quat{1.0 + i, -0.3 * i, 1.0 / (i + 3.0), std::sqrt(5.0 + i)});
    init.velocity = {std::exp(-i) / 3.0, -1e-9 / (i + 1), 0.1 * i - 0.4};
    init.angular_velocity = {std::cos(i + 0.5) * 100.0, -std::sin(i + 0.1) * 7.0, 1.0 / (i + 1.0) / 3.0};
    init.frozen = i % 4 == 3;
    add_body(w, shapes[i % 3], 2650.0 + i / 3.0, init);
  }
  return w;
}

void expect_same_record(const BodyRecord& a, const BodyRecord& b, std::size_t i) {
  SCOPED_TRACE("body " + std::to_string(i));
  EXPECT_EQ(a.r1_m, b.r1_m);
  EXPECT_EQ(a.r2_m, b.r2_m);
  EXPECT_EQ(a.gamma2_rad, b.gamma2_rad);
  EXPECT_EQ(a.density_kg_per_m3, b.density_kg_per_m3);
  EXPECT_EQ(a.frozen, b.frozen);
  EXPECT_EQ(a.position_m, b.position_m);
  EXPECT_EQ(a.velocity_m_per_s, b.velocity_m_per_s);
  EXPECT_EQ(a.angular_velocity_rad_per_s, b.angular_velocity_rad_per_s);
  EXPECT_EQ(a.orientation, b.orientation);
  EXPECT_EQ(a.angular_momentum, b.angular_momentum);
  EXPECT_EQ(a.angular_momentum_in_body_frame, b.angular_momentum_in_body_frame);
}

TEST(StateFile, WriteThenReadGivesEveryFieldBackExactly) {
  TempFolder tmp;
  const World w = awkward_world();
  write_state_file(tmp.file("final_state.csv"), w);
  const StateFile s = read_state_file(tmp.file("final_state.csv"));
  EXPECT_EQ(s.box.lo, w.box.lo);
  EXPECT_EQ(s.box.hi, w.box.hi);
  EXPECT_EQ(s.time_s, w.time);
  const auto expected = body_records(w);
  ASSERT_EQ(s.bodies.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) expect_same_record(s.bodies[i], expected[i], i);
}

TEST(StateFile, RecordsHoldTheShapeAndFrozenFlagOfEachBody) {
  const World w = awkward_world();
  const auto r = body_records(w);
  ASSERT_EQ(r.size(), 9u);
  EXPECT_EQ(r[0].gamma2_rad, 0.0);
  EXPECT_EQ(r[0].r1_m, 0.00055 / 3.0);
  EXPECT_DOUBLE_EQ(r[1].gamma2_rad, 5.0 * std::numbers::pi / 8.0);
  EXPECT_EQ(r[1].r2_m, 0.5 * r[1].r1_m);
  EXPECT_TRUE(r[3].frozen);
  EXPECT_FALSE(r[4].frozen);
  EXPECT_EQ(r[3].velocity_m_per_s, (Vec3{})) << "a frozen body does not move";
}

TEST(StateFile, UsesSeventeenSignificantDigits) {
  TempFolder tmp;
  World w = awkward_world();
  w.time = 1.0 / 3.0;
  write_state_file(tmp.file("s.csv"), w);
  EXPECT_NE(read_text(tmp.path() / "s.csv").find("# time_s,0.33333333333333331\n"), std::string::npos);
}

TEST(StateFile, WritingLeavesOnlyTheStateFile) {
  TempFolder tmp;
  write_state_file(tmp.file("s.csv"), awkward_world());
  write_state_file(tmp.file("s.csv"), awkward_world());
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(tmp.path())) ++n;
  EXPECT_EQ(n, 1u);
}

// The message of reading `text` as state file s.csv, or "" when it reads.
std::string state_error(const TempFolder& tmp, const std::string& text) {
  write_text(tmp.path() / "s.csv", text);
  try {
    read_state_file(tmp.file("s.csv"));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::string replace_first(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(StateFile, DamagedFilesAreRefusedNamingFileAndLine) {
  TempFolder tmp;
  write_state_file(tmp.file("good.csv"), awkward_world());
  const std::string good = read_text(tmp.path() / "good.csv");
  ASSERT_EQ(state_error(tmp, good), "");
  const std::string file = tmp.file("s.csv");
  // Line 5 is the column header, lines 6.. the bodies.
  const std::string truncated = good.substr(0, good.size() - 60);
  const struct {
    const char* what;
    std::string text;
    std::string part;
  } cases[] = {
      {"truncated last row", truncated, file + ":14: "},
      {"wrong header", replace_first(good, "qw,qx", "qx,qw"), file + ":5: unexpected columns"},
      {"wrong version line", replace_first(good, "state v3", "state v9"), file + ":5: not a sheetflow state file"},
      {"no version line", replace_first(good, "# sheetflow state v3\n", ""), file + ":4: not a sheetflow state file"},
      {"missing box", replace_first(good, "# box_hi_m,", "# box_top,"), file + ": incomplete state file"},
      {"box with two numbers", replace_first(good, "# box_lo_m,", "# box_lo_m,1,"), file + ":2: box corner"},
      {"word for a number", replace_first(good, "\n0.00018333333333333334,", "\nabc,"),
       file + ":6: `abc` is not a number"},
      {"number with trailing text", replace_first(good, "\n0.00018333333333333334,", "\n0.00018333333333333334x,"),
       file + ":6: `0.00018333333333333334x` is not a number"},
      {"NaN value", replace_first(good, "\n0.00018333333333333334,", "\nnan,"), file + ":6: non-finite value `nan`"},
      {"extra column", replace_first(good, "\n0.00018333333333333334,", "\n1,0.00018333333333333334,"),
       file + ":6: expected 21 values, got 22"},
      {"no bodies", good.substr(0, good.find('\n', good.find("r1_m,")) + 1),
       file + ":5: the state file holds no bodies"},
      {"empty file", "", file + ": incomplete state file"},
      {"columns of another version",
       replace_first(good, ",Lx_kg_m2_per_s,Ly_kg_m2_per_s,Lz_kg_m2_per_s", ""),
       file + ":5: unexpected columns"},
  };
  for (const auto& c : cases) {
    const std::string m = state_error(tmp, c.text);
    EXPECT_NE(m.find(c.part), std::string::npos) << c.what << ": got \"" << m << "\"";
  }
}

TEST(StateFile, RecordsHoldTheAngularMomentumAsTheIntegratorCarriesIt) {
  const World w = awkward_world();
  const auto r = body_records(w);
  for (std::size_t i = 0; i < r.size(); ++i) {
    EXPECT_EQ(r[i].angular_momentum, w.bodies.angular_momentum[i]) << i;
    EXPECT_FALSE(r[i].angular_momentum_in_body_frame) << i;
  }
}

TEST(StateFile, AVersion2FileIsReadWithItsAngularMomentaInTheBodyFrame) {
  TempFolder tmp;
  const World w = awkward_world();
  write_state_file(tmp.file("v3.csv"), w);
  std::string text = read_text(tmp.path() / "v3.csv");
  text = replace_first(text, "# sheetflow state v3", "# sheetflow state v2");
  text = replace_first(text, ",Lx_kg_m2_per_s,Ly_kg_m2_per_s,Lz_kg_m2_per_s",
                       ",Lx_body_kg_m2_per_s,Ly_body_kg_m2_per_s,Lz_body_kg_m2_per_s");
  std::ofstream(tmp.path() / "v2.csv") << text;
  const StateFile s = read_state_file(tmp.file("v2.csv"));
  ASSERT_EQ(s.bodies.size(), w.bodies.size());
  for (const BodyRecord& r : s.bodies) EXPECT_TRUE(r.angular_momentum_in_body_frame);
  // v3 the same file: not marked.
  for (const BodyRecord& r : read_state_file(tmp.file("v3.csv")).bodies) EXPECT_FALSE(r.angular_momentum_in_body_frame);
}

TEST(StateFile, MissingFileIsRefusedNamingIt) {
  TempFolder tmp;
  try {
    read_state_file(tmp.file("absent.csv"));
    FAIL() << "read a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.csv: cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sheetflow
