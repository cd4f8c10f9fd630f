// Thomas algorithm: forward elimination of the sub-diagonal, then back substitution.
#include "sheetflow/fluid/tridiagonal.hpp"

#include <stdexcept>
#include <string>

namespace sheetflow {

void solve_tridiagonal(std::span<const double> sub, std::span<const double> diag, std::span<const double> super,
                       std::span<const double> rhs, std::span<double> solution, std::span<double> work) {
  const std::size_t n = diag.size();
  if (n == 0 || sub.size() != n || super.size() != n || rhs.size() != n || solution.size() != n || work.size() != n) {
    throw std::invalid_argument(
        "solve_tridiagonal: sub, diag, super, rhs, solution and work must all have the "
        "same non-zero length (diag has " +
        std::to_string(n) + ")");
  }
  // work[i] = c'_i, the eliminated super-diagonal; solution[i] = d'_i, the eliminated right-hand side.
  // solution[i] is written only after rhs[i] is read, so the two may share storage.
  double pivot = diag[0];
  work[0] = super[0] / pivot;
  solution[0] = rhs[0] / pivot;
  for (std::size_t i = 1; i < n; ++i) {
    pivot = diag[i] - sub[i] * work[i - 1];
    work[i] = super[i] / pivot;
    solution[i] = (rhs[i] - sub[i] * solution[i - 1]) / pivot;
  }
  for (std::size_t i = n - 1; i-- > 0;) solution[i] -= work[i] * solution[i + 1];
}

}  // namespace sheetflow
