// Slab concentrations from the grains: the paper's centre-of-mass rule and the volume-slice option.
#include "sheetflow/coupling/slab_concentration.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>
#include <vector>

#include "../testing/scene.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;

TEST(SlabConcentration, TheCentreOfMassRulePutsTheWholeVolumeInTheSlabOfTheCentre) {
  World w = testing::empty_world({0, 0, 0}, {0.01, 0.01, 0.02});
  BodyInit init;
  init.position = {0.005, 0.005, 0.00199};  // just below the face at 2 mm: slab 1
  add_body(w, CompositeShape::sphere(0.0005), 2650.0, init);
  update_derived_state(w);
  std::vector<double> c(10);
  slab_concentration(w, 0.001, ConcentrationRule::centre_of_mass, c);
  const double v = 4.0 / 3.0 * pi * 0.0005 * 0.0005 * 0.0005;
  EXPECT_NEAR(c[1], v / (1e-4 * 1e-3), 1e-15);
  EXPECT_EQ(c[0] + c[2], 0.0);
}

TEST(SlabConcentration, VolumeSlicesOfASphereAreItsExactSphericalCaps) {
  // A sphere of radius 1 mm centred on the face z = 2 mm of 1 mm slabs: half in slab 1, half in slab 2.
  World w = testing::empty_world({0, 0, 0}, {0.01, 0.01, 0.02});
  BodyInit init;
  init.position = {0.005, 0.005, 0.002};
  add_body(w, CompositeShape::sphere(0.001), 2650.0, init);
  update_derived_state(w);
  std::vector<double> c(10);
  slab_concentration(w, 0.001, ConcentrationRule::volume_slice, c);
  const double cell = 1e-4 * 1e-3, v = 4.0 / 3.0 * pi * 1e-9;
  EXPECT_NEAR(c[1] * cell, 0.5 * v, 1e-18);
  EXPECT_NEAR(c[2] * cell, 0.5 * v, 1e-18);
  // With 0.5 mm slabs the cap above z = 2.5 mm (height h = 0.5 mm) has volume π h² (3r − h)/3.
  std::vector<double> fine(40);
  slab_concentration(w, 0.0005, ConcentrationRule::volume_slice, fine);
  const double cap = pi * 0.0005 * 0.0005 * (3 * 0.001 - 0.0005) / 3.0, fine_cell = 1e-4 * 0.0005;
  EXPECT_NEAR(fine[5] * fine_cell, cap, 1e-18);             // 2.5 to 3.0 mm
  EXPECT_NEAR(fine[4] * fine_cell, 0.5 * v - cap, 1e-18);   // 2.0 to 2.5 mm
}

TEST(SlabConcentration, VolumeSlicesOfCompositeGrainsAddUpToTheirVolumeInsideTheColumn) {
  std::mt19937_64 rng(3);
  World w = testing::empty_world({0, 0, 0}, {0.01, 0.01, 0.02});
  double total = 0.0;
  for (const double z : {0.0003, 0.0047, 0.0093, 0.0113}) {  // the first pokes below the base
    BodyInit init;
    init.position = {0.005, 0.005, z};
    init.orientation = testing::random_orientation(rng);
    const CompositeShape grain = testing::beach_sand(0.0006);
    add_body(w, grain, 2650.0, init);
    total += grain.volume();
  }
  update_derived_state(w);
  std::vector<double> c(12);
  slab_concentration(w, 0.001, ConcentrationRule::volume_slice, c);
  double sum = 0.0;
  for (const double ck : c) sum += ck * 1e-4 * 1e-3;
  EXPECT_NEAR(sum, total, 1e-15 * total);
  EXPECT_GT(c[3] + c[5], 0.0);  // the grain at 4.7 mm reaches into its neighbours
}

TEST(SlabConcentration, AGrainAboveTheColumnIsInNoSlabByEitherRule) {
  World w = testing::empty_world({0, 0, 0}, {0.01, 0.01, 0.05});
  BodyInit init;
  init.position = {0.005, 0.005, 0.0123};  // CM above a 12 mm column, its lower part inside it
  add_body(w, CompositeShape::sphere(0.0006), 2650.0, init);
  init.position = {0.005, 0.005, 0.03};    // wholly above
  add_body(w, CompositeShape::sphere(0.0006), 2650.0, init);
  update_derived_state(w);
  std::vector<double> cm(12), slice(12);
  slab_concentration(w, 0.001, ConcentrationRule::centre_of_mass, cm);
  slab_concentration(w, 0.001, ConcentrationRule::volume_slice, slice);
  for (std::size_t k = 0; k < 12; ++k) EXPECT_EQ(cm[k], 0.0) << k;
  const double h = 0.0006 - 0.0003;  // the first grain's cap below 12 mm
  EXPECT_NEAR(slice[11] * 1e-4 * 1e-3, pi * h * h * (3 * 0.0006 - h) / 3.0, 1e-18);
  for (std::size_t k = 0; k < 11; ++k) EXPECT_EQ(slice[k], 0.0) << k;
}

TEST(SlabConcentration, GrainsAboveTheColumnTakeTheTopSlabsFlow) {
  EXPECT_EQ(slab_of(0.5, 0.001, 40), 39u);
  EXPECT_EQ(slab_of(0.0395, 0.001, 40), 39u);
  EXPECT_EQ(slab_of(0.0005, 0.001, 40), 0u);
  EXPECT_EQ(slab_of(-0.001, 0.001, 40), 0u);
  EXPECT_EQ(slab_of(0.001, 0.001, 40), 1u);
}

}  // namespace
}  // namespace sheetflow
