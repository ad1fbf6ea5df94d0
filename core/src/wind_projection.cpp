// Pressure projection: u <- u - grad(phi) with phi = p dt / rho, where phi solves the Poisson
// equation sum over open faces (phi_nb - phi) / dx^2 = div u* on every fluid cell. Faces with a
// prescribed velocity (solid, ground, lid, inflow) carry no pressure gradient (Neumann);
// outflow faces see phi = 0 outside (Dirichlet), which also makes the system definite.
// Solved by conjugate gradients with a Jacobi preconditioner, warm-started from the last phi.
// (Issue #3 asks for multigrid; this is the correct, slower first version.)
#include <algorithm>
#include <cmath>

#include "wind_grid_detail.hpp"

namespace kenka::detail {

namespace {

struct Poisson {
  const WindGridModel& g;
  InflowFaces in;
  std::vector<int> fluid;  // cell index of each unknown
  std::vector<int> unknown;  // unknown of each cell, -1 for solid
  std::vector<std::uint8_t> open;  // per unknown, 6 bits: faces -x +x -y +y -z +z without a prescribed velocity
  std::vector<double> diag;

  explicit Poisson(const WindGridModel& grid, const InflowFaces& inflow) : g(grid), in(inflow) {
    unknown.assign(g.solid.size(), -1);
    for (int k = 0; k < g.nz; ++k) {
      for (int j = 0; j < g.ny; ++j) {
        for (int i = 0; i < g.nx; ++i) {
          const int c = g.cell(i, j, k);
          if (g.solid[c]) continue;
          unknown[c] = static_cast<int>(fluid.size());
          fluid.push_back(c);
          std::uint8_t bits = 0;
          if (!u_fixed(g, in, i, j, k)) bits |= 1;
          if (!u_fixed(g, in, i + 1, j, k)) bits |= 2;
          if (!v_fixed(g, in, i, j, k)) bits |= 4;
          if (!v_fixed(g, in, i, j + 1, k)) bits |= 8;
          if (!w_fixed(g, i, j, k)) bits |= 16;
          if (!w_fixed(g, i, j, k + 1)) bits |= 32;
          open.push_back(bits);
          diag.push_back(static_cast<double>(__builtin_popcount(bits)));
        }
      }
    }
  }

  // Neighbour unknown through face f of cell (i, j, k), or -1 when it is outside (phi = 0).
  int neighbour(int i, int j, int k, int f) const {
    static constexpr int d[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
    const int a = i + d[f][0], b = j + d[f][1], c = k + d[f][2];
    if (a < 0 || b < 0 || c < 0 || a >= g.nx || b >= g.ny || c >= g.nz) return -1;
    return unknown[g.cell(a, b, c)];
  }

  // y = A x with A = diag - sum of open neighbours (the negated, dx^2-scaled Laplacian).
  void apply(const std::vector<double>& x, std::vector<double>& y) const {
    for (std::size_t n = 0; n < fluid.size(); ++n) {
      const int c = fluid[n];
      const int i = c % g.nx, j = (c / g.nx) % g.ny, k = c / (g.nx * g.ny);
      double sum = diag[n] * x[n];
      for (int f = 0; f < 6; ++f) {
        if (!(open[n] >> f & 1)) continue;
        const int m = neighbour(i, j, k, f);
        if (m >= 0) sum -= x[m];
      }
      y[n] = sum;
    }
  }
};

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

int project_wind(const WindGridModel& g, const WindInflow& inflow, WindGridState& s, const WindSolverSettings& settings) {
  const Poisson P(g, inflow_faces(inflow));
  const std::size_t n = P.fluid.size();
  if (n == 0) return 0;
  const double dx = g.dx_m;
  // b = -dx^2 div u* = -dx * (sum of outward face velocities)
  std::vector<double> b(n), x(n), r(n), z(n), p(n), q(n);
  for (std::size_t m = 0; m < n; ++m) {
    const int c = P.fluid[m];
    const int i = c % g.nx, j = (c / g.nx) % g.ny, k = c / (g.nx * g.ny);
    const double flux = s.u[u_index(g, i + 1, j, k)] - s.u[u_index(g, i, j, k)] + s.v[v_index(g, i, j + 1, k)] -
                        s.v[v_index(g, i, j, k)] + s.w[w_index(g, i, j, k + 1)] - s.w[w_index(g, i, j, k)];
    b[m] = -dx * flux;
    x[m] = s.pressure[c];
  }
  // Stop when |div u| dx / U <= tolerance everywhere: |r| = dx^2 |div u|.
  const double u_ref = std::max(inflow.speed_m_s, 0.1);
  const double r_stop = settings.divergence_tolerance * dx * u_ref;
  P.apply(x, q);
  for (std::size_t m = 0; m < n; ++m) r[m] = b[m] - q[m];
  auto max_abs = [](const std::vector<double>& v) {
    double a = 0.0;
    for (double e : v) a = std::max(a, std::abs(e));
    return a;
  };
  int it = 0;
  if (max_abs(r) > r_stop) {
    for (std::size_t m = 0; m < n; ++m) z[m] = r[m] / P.diag[m];
    p = z;
    double rz = dot(r, z);
    for (it = 1; it <= settings.max_iterations; ++it) {
      P.apply(p, q);
      const double alpha = rz / dot(p, q);
      for (std::size_t m = 0; m < n; ++m) {
        x[m] += alpha * p[m];
        r[m] -= alpha * q[m];
      }
      if (max_abs(r) <= r_stop) break;
      for (std::size_t m = 0; m < n; ++m) z[m] = r[m] / P.diag[m];
      const double rz_new = dot(r, z);
      const double beta = rz_new / rz;
      rz = rz_new;
      for (std::size_t m = 0; m < n; ++m) p[m] = z[m] + beta * p[m];
    }
  }
  // u <- u - grad(phi) on the open faces; phi = 0 outside the grid.
  std::vector<double> phi(g.solid.size(), 0.0);
  for (std::size_t m = 0; m < n; ++m) {
    phi[P.fluid[m]] = x[m];
    s.pressure[P.fluid[m]] = static_cast<float>(x[m]);
  }
  auto at = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= g.nx || j >= g.ny || k >= g.nz) return 0.0;
    return phi[g.cell(i, j, k)];
  };
  const InflowFaces& in = P.in;
  for (int k = 0; k < g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i <= g.nx; ++i) {
        if (!u_fixed(g, in, i, j, k)) s.u[u_index(g, i, j, k)] -= static_cast<float>((at(i, j, k) - at(i - 1, j, k)) / dx);
      }
    }
    for (int j = 0; j <= g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        if (!v_fixed(g, in, i, j, k)) s.v[v_index(g, i, j, k)] -= static_cast<float>((at(i, j, k) - at(i, j - 1, k)) / dx);
      }
    }
  }
  for (int k = 0; k <= g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        if (!w_fixed(g, i, j, k)) s.w[w_index(g, i, j, k)] -= static_cast<float>((at(i, j, k) - at(i, j, k - 1)) / dx);
      }
    }
  }
  return it;
}

}  // namespace kenka::detail
