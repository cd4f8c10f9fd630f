// Shows the Li & Sawamoto (1995) mixing length on faces (SPEC §4): κ z over a clear bed, zero inside the packed
// bed and κ (z − h) above a bed surface at h, even one that lies inside a slab, and growth damped by suspension.
#include "sheetflow/fluid/mixing_length.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace sheetflow {
namespace {

constexpr double kappa = 0.41, c_max = 0.6, dz = 1.0e-3;

std::vector<double> faces(const std::vector<double>& c) {
  std::vector<double> l(c.size() + 1, -1.0);
  li_sawamoto_mixing_length(c, dz, kappa, c_max, l);
  return l;
}

TEST(MixingLength, OverAClearBedIsKappaTimesHeight) {
  const std::vector<double> l = faces(std::vector<double>(40, 0.0));
  for (std::size_t j = 0; j <= 40; ++j) EXPECT_NEAR(l[j], kappa * static_cast<double>(j) * dz, 1e-15) << "face " << j;
}

TEST(MixingLength, VanishesInThePackedBedAndIsKappaTimesHeightAboveItsSurface) {
  // Bed surface at h = 3.4 Δz: slabs 0–2 packed (slab 1 overfilled, as the centre-of-mass rule can do), slab 3
  // packed over the lower 40 % of its thickness, so its mean concentration is 0.4 c_max; clear water above.
  std::vector<double> c(12, 0.0);
  c[0] = c_max;
  c[1] = 0.65;
  c[2] = c_max;
  c[3] = 0.4 * c_max;
  const double h = 3.4 * dz;
  const std::vector<double> l = faces(c);
  for (std::size_t j = 0; j <= 3; ++j) EXPECT_EQ(l[j], 0.0) << "face " << j << " is in the packed bed";
  for (std::size_t j = 4; j <= 12; ++j) {
    EXPECT_NEAR(l[j], kappa * (static_cast<double>(j) * dz - h), 1e-15) << "face " << j;
  }
}

TEST(MixingLength, LooseSlabsBelowTheHighestPackedSlabCountAsPacked) {
  std::vector<double> c(8, 0.0);
  c[0] = 0.2;  // looser than c_max, but below the packed slab 2: no turbulence inside the bed
  c[1] = 0.5;
  c[2] = 0.61;
  const std::vector<double> l = faces(c);
  for (std::size_t j = 0; j <= 3; ++j) EXPECT_EQ(l[j], 0.0) << "face " << j;
  for (std::size_t j = 3; j <= 8; ++j)
    EXPECT_NEAR(l[j], kappa * static_cast<double>(j - 3) * dz, 1e-15) << "face " << j;
}

TEST(MixingLength, SuspendedGrainsSlowItsGrowthInProportionToTheirConcentration) {
  // c = c_max / 2 in slabs 2–5: l grows at κ/2 there, at κ elsewhere.
  std::vector<double> c(10, 0.0);
  for (std::size_t k = 2; k <= 5; ++k) c[k] = 0.5 * c_max;
  const std::vector<double> l = faces(c);
  EXPECT_NEAR(l[2], kappa * 2.0 * dz, 1e-15);
  EXPECT_NEAR(l[6], kappa * (2.0 + 0.5 * 4.0) * dz, 1e-15);
  EXPECT_NEAR(l[10], kappa * (2.0 + 2.0 + 4.0) * dz, 1e-15);
}

TEST(MixingLength, RefusesAnOutputThatIsNotOneFacePerSlabPlusOne) {
  const std::vector<double> c(5, 0.0);
  std::vector<double> l(5);
  EXPECT_THROW(li_sawamoto_mixing_length(c, dz, kappa, c_max, l), std::invalid_argument);
}

}  // namespace
}  // namespace sheetflow
