// Symmetric tridiagonal systems, as the fast projection and the tension predictor of a chain
// make them.
#pragma once

#include <vector>

#include "kenka/math.hpp"

namespace kenka::detail {

// Solves the symmetric tridiagonal system (diag, off) x = rhs, with off[i] coupling rows i and
// i + 1, by eliminating from both ends toward the middle row (a twisted factorisation; the
// "burn at both ends" Thomas algorithm). Each elimination is a chain of dependent divisions,
// so the two chains, run side by side, take about half the time of one from end to end. The
// system is symmetric positive definite, so neither direction needs pivoting. diag and rhs
// are overwritten with the eliminated pivots (as reciprocals) and right-hand sides. The
// right-hand side may be a Vec3: three systems with one matrix, one factorisation.
template <class T>
void solve_tridiagonal_twisted(int n, double* diag, const double* off, T* rhs, T* x);
template <>
void solve_tridiagonal_twisted<double>(int n, double* diag, const double* off, double* rhs, double* x);
template <>
void solve_tridiagonal_twisted<Vec3>(int n, double* diag, const double* off, Vec3* rhs, Vec3* x);

inline void solve_tridiagonal_twisted(int n, std::vector<double>& diag, const std::vector<double>& off,
                                      std::vector<double>& rhs, std::vector<double>& x) {
  solve_tridiagonal_twisted<double>(n, diag.data(), off.data(), rhs.data(), x.data());
}

}  // namespace kenka::detail
