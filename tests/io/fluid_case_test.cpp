// The [fluid] table of a case file: every key read, the resolved case reading back equal, and bad values
// refused naming the key, with the grain-free (fluid-only) case allowed.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "temp_folder.hpp"
#include "sheetflow/io/case_reader.hpp"

namespace sheetflow {
namespace {

using testing::TempFolder;
using testing::write_text;

std::string every_fluid_option(const std::string& series_file) {
  return R"([domain]
bed_slope = 0.05
[[grains]]
count = 20
diameter_m = 0.001
[fluid]
slabs = 25
slab_thickness_m = 0.0008
density_kg_per_m3 = 1025
kinematic_viscosity_m2_per_s = 1.3e-6
mixing_length = false
von_karman = 0.4
packed_concentration = 0.62
top = "free_stream"
added_mass_coefficient = 0.6
concentration_cap = 0.7
concentration_rule = "volume_slice"
velocity_at_grain = "interpolated"
[fluid.free_stream]
kind = "series"
file = ")" + series_file + R"("
)";
}

void expect_same_fluid(const FluidSpec& a, const FluidSpec& b) {
  EXPECT_EQ(a.column.slabs, b.column.slabs);
  EXPECT_EQ(a.column.slab_thickness_m, b.column.slab_thickness_m);
  EXPECT_EQ(a.column.density_kg_per_m3, b.column.density_kg_per_m3);
  EXPECT_EQ(a.column.kinematic_viscosity_m2_per_s, b.column.kinematic_viscosity_m2_per_s);
  EXPECT_EQ(a.column.mixing_length, b.column.mixing_length);
  EXPECT_EQ(a.column.von_karman, b.column.von_karman);
  EXPECT_EQ(a.column.packed_concentration, b.column.packed_concentration);
  EXPECT_EQ(a.column.top, b.column.top);
  EXPECT_EQ(a.coupling.added_mass_coefficient, b.coupling.added_mass_coefficient);
  EXPECT_EQ(a.coupling.concentration_cap, b.coupling.concentration_cap);
  EXPECT_EQ(a.coupling.rule, b.coupling.rule);
  EXPECT_EQ(a.coupling.velocity_at_grain, b.coupling.velocity_at_grain);
  EXPECT_EQ(a.free_stream.kind, b.free_stream.kind);
  EXPECT_EQ(a.free_stream.amplitude_m_per_s, b.free_stream.amplitude_m_per_s);
  EXPECT_EQ(a.free_stream.period_s, b.free_stream.period_s);
  EXPECT_EQ(a.free_stream.phase_rad, b.free_stream.phase_rad);
  EXPECT_EQ(a.free_stream.pressure_gradient_m_per_s2, b.free_stream.pressure_gradient_m_per_s2);
  EXPECT_EQ(a.free_stream.series_file, b.free_stream.series_file);
  EXPECT_EQ(a.free_stream.series_time_s, b.free_stream.series_time_s);
  EXPECT_EQ(a.free_stream.series_velocity_m_per_s, b.free_stream.series_velocity_m_per_s);
}

TEST(FluidCase, EveryFluidKeyIsReadAndTheSeriesFileLoaded) {
  TempFolder tmp;
  write_text(tmp.path() / "u.csv", "# tunnel record\ntime_s,velocity_m_per_s\n0,0\n0.5,0.4\n1.0,-0.2\n");
  write_text(tmp.path() / "case.toml", every_fluid_option("u.csv"));
  const CaseSpec c = read_case_file(tmp.file("case.toml"));
  ASSERT_TRUE(c.fluid);
  const FluidSpec& f = *c.fluid;
  EXPECT_EQ(c.domain.bed_slope, 0.05);
  EXPECT_EQ(f.column.slabs, 25u);
  EXPECT_EQ(f.column.slab_thickness_m, 0.0008);
  EXPECT_EQ(f.column.density_kg_per_m3, 1025.0);
  EXPECT_EQ(f.column.kinematic_viscosity_m2_per_s, 1.3e-6);
  EXPECT_FALSE(f.column.mixing_length);
  EXPECT_EQ(f.column.von_karman, 0.4);
  EXPECT_EQ(f.column.packed_concentration, 0.62);
  EXPECT_EQ(f.column.top, FluidTop::free_stream);
  EXPECT_EQ(f.coupling.added_mass_coefficient, 0.6);
  EXPECT_EQ(f.coupling.concentration_cap, 0.7);
  EXPECT_EQ(f.coupling.rule, ConcentrationRule::volume_slice);
  EXPECT_EQ(f.coupling.velocity_at_grain, FluidVelocityAtGrain::interpolated);
  EXPECT_EQ(f.free_stream.kind, FreeStreamKind::series);
  EXPECT_EQ(f.free_stream.series_time_s, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(f.free_stream.series_velocity_m_per_s, (std::vector<double>{0.0, 0.4, -0.2}));
}

TEST(FluidCase, ResolvedFluidCaseReadsBackAsTheSameSpec) {
  TempFolder tmp;
  write_text(tmp.path() / "u.csv", "time_s,velocity_m_per_s\n0,0\n2,1\n");
  write_text(tmp.path() / "case.toml", every_fluid_option("u.csv"));
  const CaseSpec c = read_case_file(tmp.file("case.toml"));
  const CaseSpec back = read_case_text(write_case_toml(c), "<resolved case>");
  ASSERT_TRUE(back.fluid);
  EXPECT_EQ(back.domain.bed_slope, c.domain.bed_slope);
  expect_same_fluid(*c.fluid, *back.fluid);
  for (const char* stream : {"kind = \"sine\"\namplitude_m_per_s = 0.9\nperiod_s = 6.5\nphase_rad = \"0.5pi\"\n",
                             "kind = \"half_sine_pulse\"\namplitude_m_per_s = 1.2\nperiod_s = 4.64\n",
                             "kind = \"steady\"\npressure_gradient_m_per_s2 = 0.02\n", "kind = \"none\"\n"}) {
    const CaseSpec s = read_case_text(std::string("[fluid]\n[fluid.free_stream]\n") + stream, "case.toml");
    const CaseSpec r = read_case_text(write_case_toml(s), "<resolved case>");
    SCOPED_TRACE(stream);
    expect_same_fluid(*s.fluid, *r.fluid);
  }
}

TEST(FluidCase, TheSheetFlowTableReadsBackAsTheSameSpec) {
  const CaseSpec c = read_case_text(
      "[fluid]\n[fluid.free_stream]\nkind = \"half_sine_pulse\"\n[sheet_flow]\nsettle_s = 0.7\nperiods = 6\n"
      "discarded_periods = 2\nprofile_phases = 12\nbin_m = 0.0002\nsheet_concentration = 0.1\n"
      "bed_concentration = 0.35\nmoving_fraction = 0.02\n",
      "case.toml");
  const CaseSpec r = read_case_text(write_case_toml(c), "<resolved case>");
  ASSERT_TRUE(r.sheet_flow);
  const SheetFlowSpec &a = *c.sheet_flow, &b = *r.sheet_flow;
  EXPECT_EQ(a.settle_s, 0.7);
  EXPECT_EQ(b.settle_s, a.settle_s);
  EXPECT_EQ(b.periods, 6u);
  EXPECT_EQ(b.discarded_periods, 2u);
  EXPECT_EQ(b.profile_phases, 12u);
  EXPECT_EQ(b.bin_m, a.bin_m);
  EXPECT_EQ(b.sheet_concentration, 0.1);
  EXPECT_EQ(b.bed_concentration, 0.35);
  EXPECT_EQ(b.moving_fraction, 0.02);
}

TEST(FluidCase, AFluidWithoutGrainsIsACaseAndGrainsWithoutAFluidStillNeedGrains) {
  EXPECT_NO_THROW(read_case_text("[fluid]\n", "case.toml"));
  EXPECT_THROW(read_case_text("[domain]\nheight_m = 0.1\n", "case.toml"), CaseError);
}

std::string error_of(const std::string& text, const std::string& base = ".") {
  try {
    read_case_text(text, "case.toml", base);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

TEST(FluidCase, BadFluidValuesAreRefusedNamingTheKey) {
  TempFolder tmp;
  write_text(tmp.path() / "down.csv", "time_s,velocity_m_per_s\n0,0\n1,1\n0.5,2\n");
  write_text(tmp.path() / "one.csv", "time_s,velocity_m_per_s\n0,0\n");
  write_text(tmp.path() / "nan.csv", "time_s,velocity_m_per_s\n0,0\n1,nan\n");
  const struct {
    std::string text;
    std::vector<std::string> parts;
  } cases[] = {
      {"[fluid]\nslab = 40\n", {"`fluid.slab`", "unknown key", "slabs"}},
      {"[fluid]\nslabs = 0\n", {"`fluid.slabs`", "between 1"}},
      {"[fluid]\nslab_thickness_m = -0.001\n", {"`fluid.slab_thickness_m`", "positive"}},
      {"[fluid]\nkinematic_viscosity_m2_per_s = 0\n", {"`fluid.kinematic_viscosity_m2_per_s`"}},
      {"[fluid]\nvon_karman = 4.1\n", {"`fluid.von_karman`"}},
      {"[fluid]\npacked_concentration = 1.0\n", {"`fluid.packed_concentration`"}},
      {"[fluid]\nconcentration_cap = 0.8\n", {"`fluid.concentration_cap`", "0.791"}},
      {"[fluid]\ntop = \"lid\"\n", {"`fluid.top`", "stress_free"}},
      {"[fluid]\ntop = \"free_stream\"\n", {"`fluid.top`", "[fluid.free_stream]"}},
      {"[fluid]\nconcentration_rule = \"cm\"\n", {"`fluid.concentration_rule`", "centre_of_mass"}},
      {"[fluid]\n[fluid.free_stream]\nkind = \"wave\"\n", {"`fluid.free_stream.kind`", "sine"}},
      {"[fluid]\n[fluid.free_stream]\nkind = \"sine\"\nperiod_s = 0\n", {"`fluid.free_stream.period_s`", "positive"}},
      {"[fluid]\n[fluid.free_stream]\nkind = \"steady\"\namplitude_m_per_s = 1\n",
       {"`fluid.free_stream.amplitude_m_per_s`", "kind = \"steady\""}},
      {"[fluid]\n[fluid.free_stream]\nkind = \"half_sine_pulse\"\nphase_rad = 1\n",
       {"`fluid.free_stream.phase_rad`", "kind = \"half_sine_pulse\""}},
      {"[fluid]\n[fluid.free_stream]\nkind = \"series\"\n", {"`fluid.free_stream.file`", "missing", "time_s"}},
      {"[fluid]\n[fluid.free_stream]\nkind = \"series\"\nfile = \"down.csv\"\n",
       {"`fluid.free_stream.file`", "must increase", "row 3"}},
      {"[fluid]\n[fluid.free_stream]\nkind = \"series\"\nfile = \"one.csv\"\n", {"`fluid.free_stream.file`", "two rows"}},
      {"[fluid]\n[fluid.free_stream]\nkind = \"series\"\nfile = \"nan.csv\"\n",
       {"`fluid.free_stream.file`", "nan.csv:3:", "`nan`"}},
      {"[fluid]\n[fluid.free_stream]\nkind = \"series\"\nfile = \"none.csv\"\n", {"`fluid.free_stream.file`", "cannot open"}},
      {"[domain]\nbed_slope = 1.5\n[fluid]\n", {"`domain.bed_slope`", "[-1, 1]"}},
      {"[fluid]\n[sheet_flow]\n", {"`sheet_flow`", "sine"}},
      {"[fluid]\n[fluid.free_stream]\nkind = \"sine\"\n[sheet_flow]\nperiods = 2\ndiscarded_periods = 2\n",
       {"`sheet_flow.discarded_periods`", "scored"}},
      {"[fluid]\n[fluid.free_stream]\nkind = \"sine\"\n[sheet_flow]\nsheet_concentration = 0.5\n",
       {"`sheet_flow.sheet_concentration`", "bed_concentration"}},
      {"[fluid]\n[fluid.free_stream]\nkind = \"sine\"\n[sheet_flow]\nperiod = 5\n", {"`sheet_flow.period`", "periods"}},
      {"[domain]\nbed_slope = 0.1\ngravity_m_per_s2 = [0.5, 0, -9.8]\n[fluid]\n", {"`domain.bed_slope`", "vertical"}},
  };
  for (const auto& c : cases) {
    const std::string m = error_of(c.text, tmp.path().string());
    ASSERT_FALSE(m.empty()) << c.text;
    for (const auto& part : c.parts) EXPECT_NE(m.find(part), std::string::npos) << c.text << "\n got: " << m;
  }
}

}  // namespace
}  // namespace sheetflow
