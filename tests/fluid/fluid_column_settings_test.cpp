// Shows that the fluid column refuses impossible settings and step inputs with a message naming the setting
// or the slab, and starts at rest with the face quantities of SPEC §4.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "sheetflow/fluid/fluid_column.hpp"

namespace sheetflow {
namespace {

// Expects `act` to throw std::invalid_argument whose message holds `fragment`.
template <class Act>
void expect_refused_naming(Act act, const std::string& fragment) {
  try {
    act();
    ADD_FAILURE() << "nothing thrown; expected a message naming " << fragment;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

template <class Change>
void expect_setting_refused(Change change, const std::string& name) {
  FluidColumnSettings s;
  change(s);
  expect_refused_naming([&] { FluidColumn column(s); }, name);
}

TEST(FluidColumnSettings, ImpossibleSettingsAreRefusedByName) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_setting_refused([](FluidColumnSettings& s) { s.slabs = 0; }, "slabs");
  expect_setting_refused([](FluidColumnSettings& s) { s.slab_thickness_m = 0.0; }, "slab_thickness_m");
  expect_setting_refused([&](FluidColumnSettings& s) { s.slab_thickness_m = nan; }, "slab_thickness_m");
  expect_setting_refused([](FluidColumnSettings& s) { s.density_kg_per_m3 = -1000.0; }, "density_kg_per_m3");
  expect_setting_refused([](FluidColumnSettings& s) { s.kinematic_viscosity_m2_per_s = 0.0; },
                         "kinematic_viscosity_m2_per_s");
  expect_setting_refused([](FluidColumnSettings& s) { s.von_karman = -0.41; }, "von_karman");
  expect_setting_refused([](FluidColumnSettings& s) { s.packed_concentration = 1.0; }, "packed_concentration");
  expect_setting_refused([](FluidColumnSettings& s) { s.packed_concentration = 0.0; }, "packed_concentration");
}

TEST(FluidColumnSettings, StepInputsThatMakeNoSenseAreRefusedNamingTheSlab) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FluidColumn f{FluidColumnSettings{}};
  f.concentration()[7] = 1.0;
  expect_refused_naming([&] { f.advance(1e-3, 0.0, {}); }, "slab 7");
  f.concentration()[7] = -0.01;
  expect_refused_naming([&] { f.advance(1e-3, 0.0, {}); }, "slab 7");
  f.concentration()[7] = nan;
  expect_refused_naming([&] { f.advance(1e-3, 0.0, {}); }, "slab 7");
  f.concentration()[7] = 0.3;
  std::vector<double> source(f.slabs(), 0.0);
  source[3] = nan;
  expect_refused_naming([&] { f.advance(1e-3, 0.0, source); }, "slab 3");
  source.pop_back();
  expect_refused_naming([&] { f.advance(1e-3, 0.0, source); }, "one per slab");
  expect_refused_naming([&] { f.advance(0.0, 0.0, {}); }, "dt");
  expect_refused_naming([&] { f.advance(1e-3, nan, {}); }, "pressure gradient");
}

TEST(FluidColumnSettings, StartsAtRestWithKappaZMixingLengthAndNoStress) {
  FluidColumnSettings s;
  s.slabs = 10;
  const FluidColumn f(s);
  EXPECT_DOUBLE_EQ(f.height_m(), 10e-3);
  EXPECT_DOUBLE_EQ(f.slab_centre_m(0), 0.5e-3);
  for (const double u : f.velocity()) EXPECT_EQ(u, 0.0);
  const std::vector<double> l = f.mixing_length_m();
  ASSERT_EQ(l.size(), 11u);
  EXPECT_NEAR(l[10], 0.41 * 10e-3, 1e-15);
  for (const double tau : f.shear_stress_Pa()) EXPECT_EQ(tau, 0.0);
  s.mixing_length = false;
  for (const double x : FluidColumn(s).mixing_length_m()) EXPECT_EQ(x, 0.0);
}

}  // namespace
}  // namespace sheetflow
