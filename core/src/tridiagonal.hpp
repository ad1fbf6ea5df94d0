// Symmetric tridiagonal systems, as the fast projection of a chain makes them.
#pragma once

#include <vector>

namespace kenka::detail {

// Solves the symmetric tridiagonal system (diag, off) mu = rhs, with off[i] coupling rows i and
// i + 1, by eliminating from both ends toward the middle row (a twisted factorisation; the
// "burn at both ends" Thomas algorithm). Each elimination is a chain of dependent divisions,
// so the two chains, run side by side, take about half the time of one from end to end. The
// system is symmetric positive definite, so neither direction needs pivoting. diag and rhs
// are overwritten with the eliminated pivots (as reciprocals) and right-hand sides.
void solve_tridiagonal_twisted(int n, std::vector<double>& diag, const std::vector<double>& off,
                               std::vector<double>& rhs, std::vector<double>& mu);

}  // namespace kenka::detail
