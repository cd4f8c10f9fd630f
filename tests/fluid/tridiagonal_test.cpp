// Shows that the Thomas algorithm solves a tridiagonal system as dense Gaussian elimination does, in place
// or not, and refuses mismatched storage.
#include "sheetflow/fluid/tridiagonal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <stdexcept>
#include <vector>

namespace sheetflow {
namespace {

// Independent reference: Gaussian elimination with partial pivoting on the full n × n matrix.
std::vector<double> dense_solve(std::vector<std::vector<double>> a, std::vector<double> b) {
  const std::size_t n = b.size();
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t pivot = col;
    for (std::size_t r = col + 1; r < n; ++r) {
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    }
    std::swap(a[col], a[pivot]);
    std::swap(b[col], b[pivot]);
    for (std::size_t r = col + 1; r < n; ++r) {
      const double f = a[r][col] / a[col][col];
      for (std::size_t c = col; c < n; ++c) a[r][c] -= f * a[col][c];
      b[r] -= f * b[col];
    }
  }
  std::vector<double> x(n);
  for (std::size_t r = n; r-- > 0;) {
    double s = b[r];
    for (std::size_t c = r + 1; c < n; ++c) s -= a[r][c] * x[c];
    x[r] = s / a[r][r];
  }
  return x;
}

struct System {
  std::vector<double> sub, diag, super, rhs;
};

// A random strictly diagonally dominant system of n rows, off-diagonals of either sign.
System random_system(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> off(-1.0, 1.0), margin(0.01, 2.0), rhs(-10.0, 10.0);
  System s{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    s.sub[i] = i > 0 ? off(rng) : 0.0;
    s.super[i] = i + 1 < n ? off(rng) : 0.0;
    const double d = std::abs(s.sub[i]) + std::abs(s.super[i]) + margin(rng);
    s.diag[i] = off(rng) < 0.0 ? -d : d;
    s.rhs[i] = rhs(rng);
  }
  return s;
}

std::vector<std::vector<double>> dense(const System& s) {
  const std::size_t n = s.diag.size();
  std::vector<std::vector<double>> a(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    a[i][i] = s.diag[i];
    if (i > 0) a[i][i - 1] = s.sub[i];
    if (i + 1 < n) a[i][i + 1] = s.super[i];
  }
  return a;
}

TEST(Tridiagonal, ThomasAlgorithmAgreesWithDenseGaussianElimination) {
  for (const std::size_t n : {1u, 2u, 3u, 17u, 200u}) {
    const System s = random_system(n, 1234u + static_cast<unsigned>(n));
    const std::vector<double> reference = dense_solve(dense(s), s.rhs);
    std::vector<double> x(n), work(n);
    solve_tridiagonal(s.sub, s.diag, s.super, s.rhs, x, work);
    double scale = 0.0;
    for (const double v : reference) scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(x[i], reference[i], 1e-12 * scale) << "n = " << n << ", row " << i;
  }
}

TEST(Tridiagonal, SolvesInPlaceOverTheRightHandSide) {
  const System s = random_system(50, 99u);
  std::vector<double> separate(50), work(50), in_place = s.rhs;
  solve_tridiagonal(s.sub, s.diag, s.super, s.rhs, separate, work);
  solve_tridiagonal(s.sub, s.diag, s.super, in_place, in_place, work);
  for (std::size_t i = 0; i < 50; ++i) EXPECT_EQ(in_place[i], separate[i]) << "row " << i;
}

TEST(Tridiagonal, RefusesStorageOfTheWrongLength) {
  const System s = random_system(5, 7u);
  std::vector<double> x(5), short_work(4);
  EXPECT_THROW(solve_tridiagonal(s.sub, s.diag, s.super, s.rhs, x, short_work), std::invalid_argument);
  std::vector<double> empty;
  EXPECT_THROW(solve_tridiagonal(empty, empty, empty, empty, empty, empty), std::invalid_argument);
}

}  // namespace
}  // namespace sheetflow
