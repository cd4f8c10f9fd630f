// The cell grid bins every position in one of its cells, also one far outside the box or NaN (a diverging
// run, a damaged state): the conversion to a cell index must not overflow (found by fuzzing checkpoints).
// And its size is bounded whatever the balls: a tiny grain in a centimetre box asked for 134 million cells
// (found by fuzzing state files).
#include "sheetflow/contact/cell_list.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace sheetflow {
namespace {

TEST(CellList, APositionFarOutsideTheBoxOrNaNFallsInACellOfTheGrid) {
  Box box;
  box.hi = {0.01, 0.01, 0.02};
  CellList cells;
  cells.configure(box, 0.002);  // 5 x 5 x 10 cells
  const double nan = std::numeric_limits<double>::quiet_NaN(), far = 1e300;
  const int last = cells.nx() * cells.ny() * cells.nz() - 1;
  for (const Vec3 p : {Vec3{nan, 0.005, 0.005}, Vec3{0.005, nan, 0.005}, Vec3{0.005, 0.005, nan}, Vec3{far, far, far},
                       Vec3{-far, -far, -far}, Vec3{far, 0.005, -far}}) {
    const int c = cells.cell_of(box, p);
    EXPECT_GE(c, 0) << p.x << ' ' << p.y << ' ' << p.z;
    EXPECT_LE(c, last) << p.x << ' ' << p.y << ' ' << p.z;
  }
  // Inside the box nothing changed: the cell that holds the point, the top and bottom cells for z outside.
  EXPECT_EQ(cells.cell_of(box, {0.0055, 0.0031, 0.0139}), cells.cell_index(2, 1, 6));
  EXPECT_EQ(cells.cell_of(box, {0.0055, 0.0031, 0.5}), cells.cell_index(2, 1, 9));
  EXPECT_EQ(cells.cell_of(box, {0.0055, 0.0031, -0.5}), cells.cell_index(2, 1, 0));
}

TEST(CellList, ATinyGrainInALargeBoxGetsABoundedGridOfCellsAtLeastItsSize) {
  Box box;
  box.hi = {0.008, 0.008, 0.04};
  for (const double size : {3.3e-11, 1e-300, 1.0e-4}) {
    CellList cells;
    cells.configure(box, size);
    EXPECT_LE(std::int64_t{cells.nx()} * cells.ny() * cells.nz(), CellList::kMaxCells) << size;
    EXPECT_GE(cells.nx(), 3) << size;
    EXPECT_GE(cells.ny(), 3) << size;
    // Never smaller than asked: the neighbour search looks one cell around.
    EXPECT_GE(box.length_x() / cells.nx(), size) << size;
    EXPECT_GE((box.hi.z - box.lo.z) / cells.nz(), size) << size;
  }
  // A bed of millimetre grains keeps its grid: 1.3 mm cells in this box are 6 x 6 x 30.
  CellList usual;
  usual.configure(box, 1.3e-3);
  EXPECT_EQ(usual.nx(), 6);
  EXPECT_EQ(usual.ny(), 6);
  EXPECT_EQ(usual.nz(), 30);
  EXPECT_EQ(usual.stencil(), 1);
}

TEST(CellList, TheNeighbourSearchScansHalfSizeCellsTwoAroundWhereFiveFitAcross) {
  const Box box{{0.0, 0.0, 0.0}, {8.0e-3, 8.0e-3, 40.0e-3}};
  CellList half;
  half.configure(box, 1.3e-3, 2);  // 6 x 6 x 30 cells of the interaction range: halved
  EXPECT_EQ(half.stencil(), 2);
  EXPECT_EQ(half.nx(), 12);
  EXPECT_EQ(half.ny(), 12);
  EXPECT_EQ(half.nz(), 61);
  EXPECT_GE(box.length_x() / half.nx(), 0.5 * 1.3e-3);
  EXPECT_GE((box.hi.z - box.lo.z) / half.nz(), 0.5 * 1.3e-3);
  // A grid held to kMaxCells keeps cells at least half the range and five across, or whole-range cells.
  CellList bounded;
  bounded.configure(Box{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}}, 1e-3, 2);
  EXPECT_LE(std::int64_t{bounded.nx()} * bounded.ny() * bounded.nz(), CellList::kMaxCells);
  EXPECT_GE(bounded.nx(), 2 * bounded.stencil() + 1);
  EXPECT_GE(1.0 / bounded.nx(), 1e-3 / bounded.stencil());
  // Too small for the range: refused as before, with the range in the message.
  EXPECT_THROW(half.configure(Box{{0.0, 0.0, 0.0}, {3.0e-3, 8.0e-3, 8.0e-3}}, 1.3e-3, 2), std::invalid_argument);
}

}  // namespace
}  // namespace sheetflow
