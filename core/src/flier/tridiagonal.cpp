#include "flier/tridiagonal.hpp"

#include <algorithm>

#include "platform/wide_kernels.hpp"

namespace kenka::detail {

namespace {

template <class T>
[[gnu::always_inline]] inline void solve_twisted(int n, double* diag, const double* off, T* rhs, T* mu) {
  if (n <= 0) return;
  const int k = n / 2;                // the row where the two eliminations meet
  const int top_rows = k;             // rows 0..k-1, eliminated downward
  const int bottom_rows = n - 1 - k;  // rows k+1..n-1, upward
  // The pivots d_i = diag_i - off^2 / d_(i-1) are the chain each elimination waits on: a
  // division and a subtraction a row. Their reciprocals (kept in diag) and the multipliers
  // off / d hang off that chain, and so do the back-substitution's rhs_i / d_i and off_i / d_i,
  // which leave it a multiplication and a subtraction a row (on the 200-segment flight: 2.45k
  // cycles a solve against 2.9k with 1 / (diag - m off) as the chain).
  double top_d = 0.0, bottom_d = 0.0;
  if (top_rows > 0) {
    top_d = diag[0];
    diag[0] = 1.0 / top_d;
  }
  if (bottom_rows > 0) {
    bottom_d = diag[n - 1];
    diag[n - 1] = 1.0 / bottom_d;
  }
  for (int step = 1; step < std::max(top_rows, bottom_rows); ++step) {
    if (step < top_rows) {
      const int i = step;
      const double o = off[i - 1];
      rhs[i] -= (o * diag[i - 1]) * rhs[i - 1];
      top_d = diag[i] - (o * o) / top_d;
      diag[i] = 1.0 / top_d;
    }
    if (step < bottom_rows) {
      const int j = n - 1 - step;
      const double o = off[j];
      rhs[j] -= (o * diag[j + 1]) * rhs[j + 1];
      bottom_d = diag[j] - (o * o) / bottom_d;
      diag[j] = 1.0 / bottom_d;
    }
  }
  double pivot = diag[k];
  T r = rhs[k];
  if (top_rows > 0) {
    const double o = off[k - 1];
    pivot -= (o * o) / top_d;
    r -= (o * diag[k - 1]) * rhs[k - 1];
  }
  if (bottom_rows > 0) {
    const double o = off[k];
    pivot -= (o * o) / bottom_d;
    r -= (o * diag[k + 1]) * rhs[k + 1];
  }
  mu[k] = r * (1.0 / pivot);
  for (int step = 1; step <= std::max(top_rows, bottom_rows); ++step) {
    if (step <= top_rows) {
      const int i = k - step;
      mu[i] = rhs[i] * diag[i] - (off[i] * diag[i]) * mu[i + 1];
    }
    if (step <= bottom_rows) {
      const int j = k + step;
      mu[j] = rhs[j] * diag[j] - (off[j - 1] * diag[j]) * mu[j - 1];
    }
  }
}

// The two kinds of right-hand side as functions of their own, so that each is compiled for AVX2 as
// well (wide_kernels.hpp).
KENKA_CHAIN_CLONES void solve_twisted_scalar(int n, double* diag, const double* off, double* rhs, double* mu) {
  solve_twisted(n, diag, off, rhs, mu);
}
KENKA_CHAIN_CLONES void solve_twisted_vec3(int n, double* diag, const double* off, Vec3* rhs, Vec3* mu) {
  solve_twisted(n, diag, off, rhs, mu);
}

}  // namespace

template <>
void solve_tridiagonal_twisted<double>(int n, double* diag, const double* off, double* rhs, double* mu) {
  solve_twisted_scalar(n, diag, off, rhs, mu);
}
template <>
void solve_tridiagonal_twisted<Vec3>(int n, double* diag, const double* off, Vec3* rhs, Vec3* mu) {
  solve_twisted_vec3(n, diag, off, rhs, mu);
}

}  // namespace kenka::detail
