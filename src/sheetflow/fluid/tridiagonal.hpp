// Thomas algorithm for a tridiagonal linear system (SPEC §4: the implicit diffusion step of the fluid column).
#pragma once

#include <span>

namespace sheetflow {

// Solves sub[i] x[i-1] + diag[i] x[i] + super[i] x[i+1] = rhs[i] for i = 0 … n-1 (sub[0] and super[n-1] are
// not used). All spans have length n ≥ 1; `work` is caller-provided scratch of length n, so a call allocates
// nothing. `solution` may be the same storage as `rhs`. No pivoting: the matrix must be diagonally dominant
// (|diag| > |sub| + |super| row by row), as the backward-Euler diffusion matrix is. Throws
// std::invalid_argument on mismatched lengths.
void solve_tridiagonal(std::span<const double> sub, std::span<const double> diag, std::span<const double> super,
                       std::span<const double> rhs, std::span<double> solution, std::span<double> work);

}  // namespace sheetflow
