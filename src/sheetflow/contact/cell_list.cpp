// Counting-sort binning of balls into cells; no allocation once sized.
#include "sheetflow/contact/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sheetflow {

void CellList::configure(const Box& box, double reach, int stencil) {
  if (stencil > 1) {
    configure(box, reach, 1);  // the checks and the sizes of whole-range cells, then halved where they fit
    CellList half;
    half.configure_cells(box, reach / stencil);
    if (half.n_[0] >= 2 * stencil + 1 && half.n_[1] >= 2 * stencil + 1) {
      *this = std::move(half);
      stencil_ = stencil;
    }
    return;
  }
  configure_cells(box, reach);
  stencil_ = 1;
}

void CellList::configure_cells(const Box& box, double min_cell_size) {
  const double len[3] = {box.length_x(), box.length_y(), box.hi.z - box.lo.z};
  for (int d = 0; d < 3; ++d) {
    // (1 + 1e-12): a length that is a whole number of cells up to round-off holds that number. At most 512,
    // applied before the conversion to int, which a tiny cell size would overflow.
    const double fit = std::floor(len[d] / min_cell_size * (1.0 + 1e-12));
    n_[d] = !(fit < 512.0) ? 512 : fit < 1.0 ? 1 : static_cast<int>(fit);
    if (d < 2 && n_[d] < 3) {
      std::ostringstream m;
      m << "domain too small for the neighbour search: the periodic length in " << (d == 0 ? 'x' : 'y') << " ("
        << len[d] << " m) must be at least 3 interaction ranges (3 x " << min_cell_size
        << " m = largest ball diameter + skin). Enlarge the domain or use smaller grains.";
      throw std::invalid_argument(m.str());
    }
  }
  // Larger cells are as correct, only slower; more than kMaxCells only cost memory and binning time (a
  // grain of 1e-11 m in a centimetre box asked for 512^3 = 134 million, 0.5 GB: found by fuzzing).
  while (std::int64_t{n_[0]} * n_[1] * n_[2] > kMaxCells) {
    int& largest = *std::max_element(n_, n_ + 3);
    largest = std::max(3, largest / 2);
  }
  for (int d = 0; d < 3; ++d) inv_size_[d] = n_[d] / len[d];
  start_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]) + 1, 0);
}

int CellList::cell_of(const Box& box, const Vec3& p) const {
  // Clamped before the conversion to int, which overflows (undefined behaviour) for a far or NaN position: a
  // diverging run or a damaged state (found by fuzzing). NaN goes to cell 0; the run-time guard reports it.
  const auto cell = [](double f, int n) { return f > 0.0 ? static_cast<int>(std::min(f, n - 1.0)) : 0; };
  const Vec3 w = box.wrap(p);
  // z is not periodic: balls outside the box go to the end cells, which keeps neighbours adjacent.
  return cell_index(cell((w.x - box.lo.x) * inv_size_[0], n_[0]), cell((w.y - box.lo.y) * inv_size_[1], n_[1]),
                    cell((p.z - box.lo.z) * inv_size_[2], n_[2]));
}

void CellList::coords(int c, int& ix, int& iy, int& iz) const {
  ix = c % n_[0];
  iy = (c / n_[0]) % n_[1];
  iz = c / (n_[0] * n_[1]);
}

void CellList::bin(const Box& box, const std::vector<Vec3>& positions) {
  const std::size_t n = positions.size();
  cell_.resize(n);
  items_.resize(n);
  std::fill(start_.begin(), start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) {
    cell_[i] = cell_of(box, positions[i]);
    ++start_[static_cast<std::size_t>(cell_[i]) + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  next_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) items_[next_[static_cast<std::size_t>(cell_[i])]++] = static_cast<std::uint32_t>(i);
}

}  // namespace sheetflow
