// Uniform cell grid over the box (periodic in x and y, clamped in z) binning balls by centre.
#pragma once

#include <cstdint>
#include <vector>

#include "sheetflow/world/world.hpp"

namespace sheetflow {

class CellList {
 public:
  // At most this many cells (8 MB of cell starts), whatever the box and the balls.
  static constexpr std::int64_t kMaxCells = std::int64_t{1} << 21;

  // Cells are at least reach / stencil (m) on a side, at most 512 along a side and kMaxCells in all; a ball's
  // neighbours within `reach` are then in the cells up to stencil() away along each axis. stencil 2 (half-size
  // cells, 5 x 5 x 5 around a ball) scans 15.6 reach^3 for neighbours against 27 reach^3 with stencil 1; it
  // falls back to 1 where a periodic length would hold fewer than 5 half-size cells. Throws
  // std::invalid_argument if a periodic length holds fewer than 3 interaction ranges (the minimum image
  // would then be ambiguous).
  void configure(const Box& box, double reach, int stencil = 1);
  // How many cells around a ball's own the neighbour search scans along each axis (1 or 2).
  int stencil() const { return stencil_; }
  void bin(const Box& box, const std::vector<Vec3>& positions);

  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  int cell_of(const Box& box, const Vec3& p) const;
  int cell_index(int ix, int iy, int iz) const { return (iz * n_[1] + iy) * n_[0] + ix; }
  // Balls of cell c are items()[start(c) .. start(c+1)).
  std::uint32_t start(int c) const { return start_[static_cast<std::size_t>(c)]; }
  const std::vector<std::uint32_t>& items() const { return items_; }
  // Cell coordinates of cell c.
  void coords(int c, int& ix, int& iy, int& iz) const;

 private:
  // Cells of at least min_cell_size; throws if a periodic length holds fewer than 3.
  void configure_cells(const Box& box, double min_cell_size);
  int n_[3] = {1, 1, 1};
  int stencil_ = 1;
  double inv_size_[3] = {1.0, 1.0, 1.0};
  std::vector<std::uint32_t> start_, items_, next_;
  std::vector<int> cell_;
};

}  // namespace sheetflow
