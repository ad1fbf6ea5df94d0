#include "tridiagonal.hpp"

#include <algorithm>

namespace kenka::detail {

template <class T>
void solve_tridiagonal_twisted(int n, double* diag, const double* off, T* rhs, T* mu) {
  const int k = n / 2;  // the row where the two eliminations meet
  // Top rows 0..k-1 eliminate downward, bottom rows k+1..n-1 upward; diag becomes 1 / pivot.
  double top_inv = 0.0, bottom_inv = 0.0;
  int i = 0, j = n - 1;
  if (k > 0) {
    top_inv = 1.0 / diag[0];
    diag[0] = top_inv;
  }
  if (k < n - 1) {
    bottom_inv = 1.0 / diag[n - 1];
    diag[n - 1] = bottom_inv;
  }
  for (int step = 1; step < std::max(k, n - 1 - k); ++step) {
    if (step < k) {
      i = step;
      const double m = off[i - 1] * top_inv;
      rhs[i] -= m * rhs[i - 1];
      top_inv = 1.0 / (diag[i] - m * off[i - 1]);
      diag[i] = top_inv;
    }
    if (step < n - 1 - k) {
      j = n - 1 - step;
      const double m = off[j] * bottom_inv;
      rhs[j] -= m * rhs[j + 1];
      bottom_inv = 1.0 / (diag[j] - m * off[j]);
      diag[j] = bottom_inv;
    }
  }
  double pivot = diag[k];
  T r = rhs[k];
  if (k > 0) {
    const double m = off[k - 1] * diag[k - 1];
    pivot -= m * off[k - 1];
    r -= m * rhs[k - 1];
  }
  if (k < n - 1) {
    const double m = off[k] * diag[k + 1];
    pivot -= m * off[k];
    r -= m * rhs[k + 1];
  }
  mu[k] = r * (1.0 / pivot);
  for (int step = 1; step <= std::max(k, n - 1 - k); ++step) {
    if (step <= k) {
      i = k - step;
      mu[i] = (rhs[i] - off[i] * mu[i + 1]) * diag[i];
    }
    if (step <= n - 1 - k) {
      j = k + step;
      mu[j] = (rhs[j] - off[j - 1] * mu[j - 1]) * diag[j];
    }
  }
}

template void solve_tridiagonal_twisted<double>(int, double*, const double*, double*, double*);
template void solve_tridiagonal_twisted<Vec3>(int, double*, const double*, Vec3*, Vec3*);

}  // namespace kenka::detail
