// The two-ended tridiagonal solve of the fast projection, against a closed form and against
// Eigen's dense LDL^T on the same systems.
#include "flier/tridiagonal.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "kenka/rng.hpp"

namespace kenka::detail {
namespace {

// A straight chain of n equal segments between two fixed ends, every node of unit inverse
// mass, every segment stretched by 1: the projection's system is the discrete Dirichlet
// Laplacian tridiag(-1, 2, -1) mu = 1, whose solution is mu_i = (i + 1)(n - i) / 2 (the
// discrete Poisson problem with u_{-1} = u_n = 0; its second difference is -1 everywhere).
TEST(Tridiagonal, DiscreteLaplacianMatchesItsClosedForm) {
  for (int n : {1, 2, 3, 4, 5, 8, 101, 200}) {
    std::vector<double> diag(n, 2.0), off(n, -1.0), rhs(n, 1.0), mu(n, 0.0);
    off[n - 1] = 0.0;
    solve_tridiagonal_twisted(n, diag, off, rhs, mu);
    for (int i = 0; i < n; ++i) {
      const double expected = 0.5 * (i + 1) * (n - i);
      EXPECT_NEAR(mu[i], expected, 1e-12 * expected * n) << "n " << n << " row " << i;
    }
  }
}

// Random symmetric positive definite systems with the spread of the projection's (node
// inverse masses from a few to 4000, a kite row a thousand times heavier): the solution
// agrees with a dense solve to rounding.
TEST(Tridiagonal, AgreesWithADenseSolveOnRandomPositiveDefiniteSystems) {
  Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + static_cast<int>(rng.next() % 64);
    // J W J^T of a chain: row i couples w_i and w_{i+1} with an off-diagonal -w_{i+1} c_i,
    // |c_i| <= 1 the cosine between neighbouring segments.
    std::vector<double> w(n + 1);
    for (double& x : w) x = std::exp(rng.uniform(std::log(4.0), std::log(4000.0)));
    if (trial % 2 == 0) w[n] = 4.0;  // a heavy kite at the end
    std::vector<double> diag(n), off(n, 0.0), rhs(n), mu(n);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) {
      diag[i] = w[i] + w[i + 1];
      if (i + 1 < n) off[i] = -w[i + 1] * rng.uniform(0.5, 1.0);
      rhs[i] = rng.uniform(-1e-3, 1e-3);
      a(i, i) = diag[i];
      if (i + 1 < n) a(i, i + 1) = a(i + 1, i) = off[i];
      b(i) = rhs[i];
    }
    const Eigen::VectorXd x = a.ldlt().solve(b);
    solve_tridiagonal_twisted(n, diag, off, rhs, mu);
    const double scale = x.cwiseAbs().maxCoeff();
    for (int i = 0; i < n; ++i) EXPECT_NEAR(mu[i], x(i), 1e-9 * scale) << "trial " << trial << " row " << i;
  }
}

// Rows the projection drops (slack segments) are identity rows with no coupling: they solve
// to zero and split the system into independent pieces.
TEST(Tridiagonal, DroppedRowsSolveToZeroAndSplitTheSystem) {
  const int n = 7;
  std::vector<double> diag(n, 2.0), off(n, -1.0), rhs(n, 1.0), mu(n, 0.0);
  diag[3] = 1.0;
  rhs[3] = 0.0;
  off[2] = off[3] = 0.0;
  off[n - 1] = 0.0;
  solve_tridiagonal_twisted(n, diag, off, rhs, mu);
  EXPECT_EQ(mu[3], 0.0);
  // Each side is a 3-row Dirichlet Laplacian: mu = 1.5, 2, 1.5.
  for (int i : {0, 2, 4, 6}) EXPECT_NEAR(mu[i], 1.5, 1e-14);
  for (int i : {1, 5}) EXPECT_NEAR(mu[i], 2.0, 1e-14);
}

}  // namespace
}  // namespace kenka::detail
