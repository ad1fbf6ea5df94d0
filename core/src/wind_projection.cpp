// Pressure projection: u <- u - grad(phi) with phi = p dt / rho, where phi solves the Poisson
// equation sum over open faces (phi_nb - phi) / dx^2 = div u* on every fluid cell. Faces with a
// prescribed velocity (solid, ground, lid, inflow) carry no pressure gradient (Neumann);
// outflow faces see phi = 0 outside (Dirichlet), which also makes the system definite.
// Solved by conjugate gradients with a Jacobi preconditioner, warm-started from the last phi,
// on settings.threads threads with results independent of their number.
// (Issue #3 asks for multigrid; this is the correct, slower first version.)
#include <algorithm>
#include <array>
#include <cmath>

#include "wind_grid_detail.hpp"

namespace kenka::detail {

namespace {

// The Poisson system's structure: which cells are unknowns, and for each unknown the unknowns
// across its open faces (-1 where the face opens to the outside, phi = 0 there).
struct Poisson {
  int nx = 0, ny = 0, nz = 0;
  InflowFaces in;
  std::uint64_t solid_hash = 0;
  std::vector<int> fluid;    // cell index of each unknown
  std::vector<int> unknown;  // unknown of each cell, -1 for solid
  std::vector<std::array<int, 6>> across;  // per unknown: the neighbour unknown, -1 outside, -2 closed
  std::vector<double> diag;

  Poisson() = default;
  Poisson(const WindGridModel& g, const InflowFaces& inflow, std::uint64_t hash) : nx(g.nx), ny(g.ny), nz(g.nz), in(inflow), solid_hash(hash) {
    unknown.assign(g.solid.size(), -1);
    for (std::size_t c = 0; c < g.solid.size(); ++c) {
      if (g.solid[c]) continue;
      unknown[c] = static_cast<int>(fluid.size());
      fluid.push_back(static_cast<int>(c));
    }
    static constexpr int d[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
    across.resize(fluid.size());
    diag.resize(fluid.size());
    for (std::size_t n = 0; n < fluid.size(); ++n) {
      const int c = fluid[n];
      const int i = c % nx, j = (c / nx) % ny, k = c / (nx * ny);
      const bool open[6] = {!u_fixed(g, in, i, j, k), !u_fixed(g, in, i + 1, j, k), !v_fixed(g, in, i, j, k),
                            !v_fixed(g, in, i, j + 1, k), !w_fixed(g, i, j, k),      !w_fixed(g, i, j, k + 1)};
      int count = 0;
      for (int f = 0; f < 6; ++f) {
        if (!open[f]) {
          across[n][f] = -2;
          continue;
        }
        ++count;
        const int a = i + d[f][0], b = j + d[f][1], e = k + d[f][2];
        const bool outside = a < 0 || b < 0 || e < 0 || a >= nx || b >= ny || e >= nz;
        across[n][f] = outside ? -1 : unknown[g.cell(a, b, e)];
      }
      diag[n] = count;
    }
  }

  bool matches(const WindGridModel& g, const InflowFaces& inflow, std::uint64_t hash) const {
    return nx == g.nx && ny == g.ny && nz == g.nz && in.x_lo == inflow.x_lo && in.x_hi == inflow.x_hi &&
           in.y_lo == inflow.y_lo && in.y_hi == inflow.y_hi && solid_hash == hash;
  }

  // y = A x with A = diag - sum of open neighbours (the negated, dx^2-scaled Laplacian), for
  // the unknowns [begin, end).
  void apply(const std::vector<double>& x, std::vector<double>& y, std::size_t begin, std::size_t end) const {
    for (std::size_t n = begin; n < end; ++n) {
      double sum = diag[n] * x[n];
      for (int m : across[n]) {
        if (m >= 0) sum -= x[m];
      }
      y[n] = sum;
    }
  }
};

std::uint64_t hash_solid(const std::vector<std::uint8_t>& solid) {
  std::uint64_t h = 1469598103934665603ull;
  for (auto b : solid) {
    h ^= b;
    h *= 1099511628211ull;
  }
  return h;
}

// The structure depends only on the grid and on which side faces let the wind in: built once
// and kept (per thread) until either changes.
const Poisson& poisson_for(const WindGridModel& g, const InflowFaces& in) {
  thread_local Poisson cached;
  const std::uint64_t h = hash_solid(g.solid);
  if (!cached.matches(g, in, h) || cached.unknown.size() != g.solid.size()) cached = Poisson(g, in, h);
  return cached;
}

}  // namespace

int project_wind(const WindGridModel& g, const WindInflow& inflow, WindGridState& s, const WindSolverSettings& settings) {
  const Poisson& P = poisson_for(g, inflow_faces(inflow));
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
  P.apply(x, q, 0, n);
  for (std::size_t m = 0; m < n; ++m) r[m] = b[m] - q[m];
  auto max_abs = [](const std::vector<double>& v) {
    double a = 0.0;
    for (double e : v) a = std::max(a, std::abs(e));
    return a;
  };
  // Conjugate gradients; each loop is cut into fixed chunks (parallel_chunks.hpp), and the dot
  // products and maxima are combined over the chunks in order, whatever the thread count.
  const int threads = settings.threads;
  const int chunks = std::max(1, chunk_count(n));
  std::vector<double> part(chunks), part2(chunks);
  int it = 0;
  if (settings.method == WindSolverSettings::Method::Jacobi && max_abs(r) > r_stop) {
    // The plain baseline: x <- x + D^-1 (b - A x) until the residual is small enough.
    for (it = 1; it <= settings.max_iterations; ++it) {
      parallel_chunks(threads, n, [&](std::size_t b0, std::size_t e0, int) {
        for (std::size_t m = b0; m < e0; ++m) z[m] = x[m] + r[m] / P.diag[m];
      });
      x.swap(z);
      parallel_chunks(threads, n, [&](std::size_t b0, std::size_t e0, int c) {
        P.apply(x, q, b0, e0);
        double worst = 0.0;
        for (std::size_t m = b0; m < e0; ++m) {
          r[m] = b[m] - q[m];
          worst = std::max(worst, std::abs(r[m]));
        }
        part2[c] = worst;
      });
      double worst = 0.0;
      for (double w : part2) worst = std::max(worst, w);
      if (worst <= r_stop) break;
    }
  } else if (max_abs(r) > r_stop) {
    parallel_chunks(threads, n, [&](std::size_t b, std::size_t e, int c) {
      double rz = 0.0;
      for (std::size_t m = b; m < e; ++m) {
        z[m] = r[m] / P.diag[m];
        p[m] = z[m];
        rz += r[m] * z[m];
      }
      part[c] = rz;
    });
    double rz = ordered_sum(part);
    for (it = 1; it <= settings.max_iterations; ++it) {
      parallel_chunks(threads, n, [&](std::size_t b, std::size_t e, int c) {
        P.apply(p, q, b, e);
        double pq = 0.0;
        for (std::size_t m = b; m < e; ++m) pq += p[m] * q[m];
        part[c] = pq;
      });
      const double alpha = rz / ordered_sum(part);
      parallel_chunks(threads, n, [&](std::size_t b, std::size_t e, int c) {
        double worst = 0.0, rz_new = 0.0;
        for (std::size_t m = b; m < e; ++m) {
          x[m] += alpha * p[m];
          r[m] -= alpha * q[m];
          worst = std::max(worst, std::abs(r[m]));
          z[m] = r[m] / P.diag[m];
          rz_new += r[m] * z[m];
        }
        part[c] = rz_new;
        part2[c] = worst;
      });
      double worst = 0.0;
      for (double w : part2) worst = std::max(worst, w);
      if (worst <= r_stop) break;
      const double rz_new = ordered_sum(part);
      const double beta = rz_new / rz;
      rz = rz_new;
      parallel_chunks(threads, n, [&](std::size_t b, std::size_t e, int) {
        for (std::size_t m = b; m < e; ++m) p[m] = z[m] + beta * p[m];
      });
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
  for_each_face(g, threads, [&](int axis, int i, int j, int k, std::size_t q) {
    if (axis == 0 && !u_fixed(g, in, i, j, k)) s.u[q] -= static_cast<float>((at(i, j, k) - at(i - 1, j, k)) / dx);
    if (axis == 1 && !v_fixed(g, in, i, j, k)) s.v[q] -= static_cast<float>((at(i, j, k) - at(i, j - 1, k)) / dx);
    if (axis == 2 && !w_fixed(g, i, j, k)) s.w[q] -= static_cast<float>((at(i, j, k) - at(i, j, k - 1)) / dx);
  });
  return it;
}

}  // namespace kenka::detail
