// Pressure projection: u <- u - grad(phi) with phi = p dt / rho, where phi solves the Poisson
// equation sum over open faces (phi_nb - phi) / dx^2 = div u* on every fluid cell (the system
// of wind_poisson.hpp). Faces with a prescribed velocity (solid, ground, walls, inflow) carry
// no pressure gradient (Neumann); outflow faces and the open top see phi = 0 outside
// (Dirichlet). Solved by conjugate gradients preconditioned with a multigrid V-cycle (or, as
// baselines, with the diagonal alone, or by plain Jacobi iteration), warm-started from the last
// phi, on settings.threads threads with results independent of their number.
#include <algorithm>
#include <cmath>

#include "wind_grid_detail.hpp"
#include "wind_poisson.hpp"

namespace kenka::detail {

namespace {

// The hierarchy depends only on the grid and on which sides are open: built once and kept (per
// thread) until either changes.
struct Cached {
  int nx = -1, ny = -1, nz = -1;
  OpenSides open{};
  std::uint64_t solid_hash = 0;
  Multigrid mg;
  // No face opens to the outside (a closed box): phi is defined up to a constant, and the
  // system is solved in the space of zero-mean vectors (conjugate gradients converge on a
  // singular system whose right-hand side has no part along its null space).
  bool closed = false;
  std::vector<std::uint8_t> free_face[3];  // per u, v, w face: 1 where the projection may change it
  std::vector<float> work[6];              // the solver's b, x, r, z, p, q
};

const OpenSides open_sides(const WindGridModel& g, const InflowFaces& in) {
  const bool box = g.boundaries.kind == WindBoundaries::Kind::Box;
  return {in.x_lo == SideFace::Open,
          in.x_hi == SideFace::Open,
          in.y_lo == SideFace::Open,
          in.y_hi == SideFace::Open,
          false,
          !box};
}

Cached& structure_for(const WindGridModel& g, const InflowFaces& in) {
  thread_local Cached cached;
  const std::uint64_t h = solid_key(g);
  const OpenSides open = open_sides(g, in);
  if (cached.nx != g.nx || cached.ny != g.ny || cached.nz != g.nz || cached.open != open || cached.solid_hash != h) {
    std::vector<std::uint8_t> fluid(g.solid.size());
    for (std::size_t c = 0; c < g.solid.size(); ++c) fluid[c] = g.solid[c] ? 0 : 1;
    cached.mg = Multigrid(g.nx, g.ny, g.nz, fluid, open);
    cached.closed = std::find(open.begin(), open.end(), true) == open.end();
    cached.nx = g.nx;
    cached.ny = g.ny;
    cached.nz = g.nz;
    cached.open = open;
    cached.solid_hash = h;
    for (std::vector<float>& v : cached.work) v.assign(cached.mg.finest().size(), 0.0f);
    cached.free_face[0].assign(static_cast<std::size_t>(g.nx + 1) * g.ny * g.nz, 0);
    cached.free_face[1].assign(static_cast<std::size_t>(g.nx) * (g.ny + 1) * g.nz, 0);
    cached.free_face[2].assign(static_cast<std::size_t>(g.nx) * g.ny * (g.nz + 1), 0);
    for_each_face(g, 1, [&](int axis, int i, int j, int k, std::size_t f) {
      const bool fixed = axis == 0   ? u_fixed(g, in, i, j, k)
                         : axis == 1 ? v_fixed(g, in, i, j, k)
                                     : w_fixed(g, i, j, k);
      cached.free_face[axis][f] = fixed ? 0 : 1;
    });
  }
  return cached;
}

// Per-chunk partials combined in chunk order: the same sums whatever the thread count.
struct RowLoop {
  const PoissonLevel& L;
  int threads;
  int chunks;
  std::vector<double> a, b;
  RowLoop(const PoissonLevel& level, int t)
      : L(level), threads(t), chunks(std::max(1, level.rows() * level.nx / 4096)) {
    a.assign(chunks, 0.0);
    b.assign(chunks, 0.0);
  }
  template <typename Fn>
  void run(Fn&& fn) {
    // Each chunk sums into locals and stores once: neighbouring chunks' partials share a cache
    // line, and the two threads writing them in turn would pass it back and forth.
    parallel_chunks_of(threads, static_cast<std::size_t>(L.rows()), chunks, [&](std::size_t r0, std::size_t r1, int c) {
      double pa = 0.0, pb = 0.0;
      fn(static_cast<int>(r0), static_cast<int>(r1), pa, pb);
      a[c] = pa;
      b[c] = pb;
    });
  }
  double sum_a() const { return ordered_sum(a); }
  double max_b() const { return *std::max_element(b.begin(), b.end()); }
};

}  // namespace

int project_wind(const WindGridModel& g, const WindInflow& inflow, WindGridState& s,
                 const WindSolverSettings& settings) {
  const InflowFaces in = inflow_faces(g, inflow);
  Cached& structure = structure_for(g, in);
  Multigrid& mg = structure.mg;
  const PoissonLevel& L = mg.finest();
  if (L.fluid_cells == 0) return 0;
  const double dx = g.dx_m;
  const std::size_t n = L.size();
  // The solver's vectors, kept with the structure: zeroed when it is built, and since only the
  // fluid cells are ever written, the ghosts and solid cells stay zero. Named by reference: the
  // helper threads' lambdas below must see the caller's.
  std::vector<float>&b = structure.work[0], &x = structure.work[1], &r = structure.work[2], &z = structure.work[3],
  &p = structure.work[4], &q = structure.work[5];
  const int threads = settings.threads;
  const bool wide = settings.wide_kernels && wide_kernels_available();
  RowLoop loop(L, threads);
  // b = -dx^2 div u* = -dx * (sum of outward face velocities); x = the last phi
  // Solid cells get zeros, which they hold anyway: a loop without branches.
  loop.run([&](int r0, int r1, double&, double&) {
    for (int rr = r0; rr < r1; ++rr) {
      const int j = rr % g.ny, k = rr / g.ny;
      const float* u = s.u.data() + u_index(g, 0, j, k);
      const float *v0 = s.v.data() + v_index(g, 0, j, k), *v1 = s.v.data() + v_index(g, 0, j + 1, k);
      const float *w0 = s.w.data() + w_index(g, 0, j, k), *w1 = s.w.data() + w_index(g, 0, j, k + 1);
      const float* phi = s.pressure.data() + g.cell(0, j, k);
      const int c0 = L.at(0, j, k);
      for (int i = 0; i < g.nx; ++i) {
        const bool fluid = L.diag[c0 + i] != 0.0f;
        const double flux = u[i + 1] - u[i] + v1[i] - v0[i] + w1[i] - w0[i];
        b[c0 + i] = fluid ? static_cast<float>(-dx * flux) : 0.0f;
        x[c0 + i] = fluid ? phi[i] : 0.0f;
      }
    }
  });
  // The mean over the fluid cells, taken off where the system is singular (in chunk order).
  auto remove_mean = [&](std::vector<float>& v) {
    if (!structure.closed) return;
    double sum = 0.0;
    for (std::size_t c = 0; c < n; ++c) sum += L.diag[c] > 0.0f ? v[c] : 0.0f;
    const float mean = static_cast<float>(sum / L.fluid_cells);
    for (std::size_t c = 0; c < n; ++c) {
      if (L.diag[c] > 0.0f) v[c] -= mean;
    }
  };
  remove_mean(b);  // the net flux into a closed box is zero up to rounding
  // Stop when |div u| dx / U <= tolerance everywhere: |r| = dx^2 |div u|.
  const double r_stop = settings.divergence_tolerance * dx * reference_speed(g, inflow);
  auto row = [&](int r_index) { return L.row_start(r_index); };
  // r = b - A x, and max |r| (in loop.max_b())
  auto residual = [&] {
    loop.run([&](int r0, int r1, double&, double& worst) {
      apply_poisson(L, x.data(), q.data(), r0, r1, wide);
      worst = 0.0;
      for (int rr = r0; rr < r1; ++rr) {
        for (int c = row(rr); c < row(rr) + L.nx; ++c) {
          r[c] = b[c] - q[c];
          worst = std::max(worst, static_cast<double>(std::abs(r[c])));
        }
      }
    });
  };
  residual();
  int it = 0;
  if (loop.max_b() > r_stop) {
    using Method = WindSolverSettings::Method;
    if (settings.method == Method::Jacobi) {
      // The plain baseline: x <- x + D^-1 (b - A x) until the residual is small enough.
      for (it = 1; it <= settings.max_iterations; ++it) {
        loop.run([&](int r0, int r1, double&, double&) {
          for (int rr = r0; rr < r1; ++rr) {
            for (int c = row(rr); c < row(rr) + L.nx; ++c) z[c] = x[c] + r[c] * L.inv_diag[c];
          }
        });
        x.swap(z);
        residual();
        if (loop.max_b() <= r_stop) break;
      }
    } else {
      const bool multigrid = settings.method == Method::MultigridCG;
      // z = M^-1 r, and r . z
      auto precondition = [&]() {
        if (multigrid) {
          mg.precondition(r.data(), z.data(), threads, wide);
        } else {
          for (std::size_t c = 0; c < n; ++c) z[c] = r[c] * L.inv_diag[c];
        }
        remove_mean(z);
        loop.run([&](int r0, int r1, double& rz, double&) {
          rz = 0.0;
          for (int rr = r0; rr < r1; ++rr) {
            for (int c = row(rr); c < row(rr) + L.nx; ++c) rz += static_cast<double>(r[c]) * z[c];
          }
        });
        return loop.sum_a();
      };
      double rz = precondition();
      p = z;
      for (it = 1; it <= settings.max_iterations; ++it) {
        loop.run([&](int r0, int r1, double& pq, double&) {
          apply_poisson(L, p.data(), q.data(), r0, r1, wide);
          pq = 0.0;
          for (int rr = r0; rr < r1; ++rr) {
            for (int c = row(rr); c < row(rr) + L.nx; ++c) pq += static_cast<double>(p[c]) * q[c];
          }
        });
        const double pq = loop.sum_a();
        if (!(pq > 0.0)) break;  // converged to the float precision already
        const float alpha = static_cast<float>(rz / pq);
        loop.run([&](int r0, int r1, double&, double& worst) {
          worst = 0.0;
          for (int rr = r0; rr < r1; ++rr) {
            for (int c = row(rr); c < row(rr) + L.nx; ++c) {
              x[c] += alpha * p[c];
              r[c] -= alpha * q[c];
              worst = std::max(worst, static_cast<double>(std::abs(r[c])));
            }
          }
        });
        if (loop.max_b() <= r_stop) break;
        const double rz_new = precondition();
        const float beta = static_cast<float>(rz_new / rz);
        rz = rz_new;
        loop.run([&](int r0, int r1, double&, double&) {
          for (int rr = r0; rr < r1; ++rr) {
            for (int c = row(rr); c < row(rr) + L.nx; ++c) p[c] = z[c] + beta * p[c];
          }
        });
      }
    }
  }
  // u <- u - grad(phi) on the open faces; phi = 0 outside the grid (the ghosts).
  loop.run([&](int r0, int r1, double&, double&) {
    for (int rr = r0; rr < r1; ++rr) {
      const int j = rr % g.ny, k = rr / g.ny;
      for (int i = 0; i < g.nx; ++i) s.pressure[g.cell(i, j, k)] = x[L.at(i, j, k)];
    }
  });
  const float inv_dx = static_cast<float>(1.0 / dx);
  std::vector<float>* field[3] = {&s.u, &s.v, &s.w};
  const int stride[3] = {1, L.sx, L.sxy};
  for (int axis = 0; axis < 3; ++axis) {
    const int sx = g.nx + (axis == 0), sy = g.ny + (axis == 1), sz = g.nz + (axis == 2);
    float* vel = field[axis]->data();
    const std::uint8_t* open = structure.free_face[axis].data();
    const int rows = sy * sz, d = stride[axis];
    parallel_chunks_of(threads, static_cast<std::size_t>(rows), std::max(1, rows * sx / 4096),
                       [&](std::size_t r0, std::size_t r1, int) {
                         for (std::size_t r = r0; r < r1; ++r) {
                           const int j = static_cast<int>(r) % sy, k = static_cast<int>(r) / sy;
                           const float* phi = x.data() + L.at(0, j, k);
                           float* row = vel + r * sx;
                           const std::uint8_t* row_open = open + r * sx;
                           for (int i = 0; i < sx; ++i) {
                             const float change = (phi[i] - phi[i - d]) * inv_dx;
                             row[i] = row_open[i] ? row[i] - change : row[i];
                           }
                         }
                       });
  }
  return it;
}

}  // namespace kenka::detail
