// Pressure projection: u <- u - grad(phi) with phi = p dt / rho, where phi solves the Poisson
// equation sum over open faces (phi_nb - phi) / dx^2 = div u* on every fluid cell (the system
// of wind_poisson.hpp). Faces with a prescribed velocity (solid, ground, walls, inflow) carry
// no pressure gradient (Neumann); outflow faces and the open top see phi = 0 outside
// (Dirichlet). Solved by conjugate gradients preconditioned with a multigrid V-cycle (or, as
// baselines, with the diagonal alone, or by plain Jacobi iteration), warm-started from the last
// phi, on settings.threads threads with results independent of their number.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "platform/wide_kernels.hpp"
#include "wind/wind_grid_detail.hpp"
#include "wind/wind_poisson.hpp"

namespace kenka::detail {

namespace {

// The leftover's guess (Multigrid::leftover_guess): the weight of the next level's V-cycle and of the
// Jacobi step. Measured on the standard match's wind (900 steps, iterations a step): coarse 0.2
// and Jacobi 1.0 give 0.04; 0.3 / 0.75, 0.05; 0.2 / 0.5, 0.13; the coarse part alone (0.3), 0.51;
// Jacobi alone, 0.75 (one sweep) to 0.20 (eight). A V-cycle alone overshoots about threefold (the
// conjugate gradients' own step length on it is 0.33-0.35).
constexpr float kLeftoverCoarseWeight = 0.2f;
constexpr float kLeftoverJacobiWeight = 1.0f;

}  // namespace

// The hierarchy depends only on the grid and on which sides are open: built once and kept (by
// the workspace) until either changes.
struct WindProjectionCache {
  int nx = -1, ny = -1, nz = -1;
  OpenSides open{};
  std::vector<std::uint8_t> solid;  // the grid's solid cells the hierarchy is of
  Multigrid mg;
  // No face opens to the outside (a closed box): phi is defined up to a constant, and the
  // system is solved in the space of zero-mean vectors (conjugate gradients converge on a
  // singular system whose right-hand side has no part along its null space).
  bool closed = false;
  std::vector<std::uint8_t> free_face[3];  // per u, v, w face: 1 where the projection may change it
  std::vector<float> work[6];              // the solver's b, x, r, z, p, q
};
void free_scratch(WindProjectionCache* p) {
  delete p;
}

namespace {
using Cached = WindProjectionCache;

const OpenSides open_sides(const WindGridModel& g, const InflowFaces& in) {
  const bool box = g.boundaries.kind == WindBoundaries::Kind::Box;
  return {in.x_lo == SideFace::Open,
          in.x_hi == SideFace::Open,
          in.y_lo == SideFace::Open,
          in.y_hi == SideFace::Open,
          false,
          !box};
}

Cached& structure_for(const WindGridModel& g, const InflowFaces& in, WindWorkspace& workspace) {
  Cached& cached = workspace.projection.get();
  const OpenSides open = open_sides(g, in);
  if (cached.nx != g.nx || cached.ny != g.ny || cached.nz != g.nz || cached.open != open || cached.solid != g.solid) {
    std::vector<std::uint8_t> fluid(g.solid.size());
    for (std::size_t c = 0; c < g.solid.size(); ++c) fluid[c] = g.solid[c] ? 0 : 1;
    cached.mg = Multigrid(g.nx, g.ny, g.nz, fluid, open);
    cached.closed = std::find(open.begin(), open.end(), true) == open.end();
    cached.nx = g.nx;
    cached.ny = g.ny;
    cached.nz = g.nz;
    cached.open = open;
    cached.solid = g.solid;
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
  // What max_b() gives after a pass done outside run() (a maximum of absolute values, so >= 0).
  void set_max_b(double m) {
    std::fill(b.begin(), b.end(), 0.0);
    b[0] = m;
  }

  // a[c] = the dot product of x and y over chunk c's cells, in the cells' order as run() would
  // sum it; `before(r0, r1)` first does a chunk's own work. The chunks in groups (four to a
  // group where they divide so, as at the wind's grids), four chunks of equal rows at a time
  // with their four sums side by side: each addition waits for the one before in its sum, and
  // one sum at a time left the CPU idle most of each wait. Other chunks one at a time. The same
  // partials either way, so the same bits.
  template <typename Before>
  void dot(const float* x, const float* y, Before&& before) {
    constexpr int kSide = 4;
    const std::size_t rows = static_cast<std::size_t>(L.rows());
    parallel_chunks_of(threads, static_cast<std::size_t>(chunks), (chunks + kSide - 1) / kSide,
                       [&](std::size_t c_begin, std::size_t c_end, int) {
                         for (std::size_t c = c_begin; c < c_end; c += kSide) {
                           const int side = static_cast<int>(std::min<std::size_t>(kSide, c_end - c));
                           std::size_t r0[kSide], r1[kSide];
                           bool even = side == kSide;
                           for (int q = 0; q < side; ++q) {
                             chunk_range(rows, chunks, static_cast<int>(c) + q, r0[q], r1[q]);
                             before(static_cast<int>(r0[q]), static_cast<int>(r1[q]));
                             even = even && r1[q] - r0[q] == r1[0] - r0[0];
                           }
                           if (even) {
                             double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
                             for (std::size_t t = 0; t < r1[0] - r0[0]; ++t) {
                               const int b0 = L.row_start(static_cast<int>(r0[0] + t));
                               const int b1 = L.row_start(static_cast<int>(r0[1] + t));
                               const int b2 = L.row_start(static_cast<int>(r0[2] + t));
                               const int b3 = L.row_start(static_cast<int>(r0[3] + t));
                               for (int i = 0; i < L.nx; ++i) {
                                 s0 += static_cast<double>(x[b0 + i]) * y[b0 + i];
                                 s1 += static_cast<double>(x[b1 + i]) * y[b1 + i];
                                 s2 += static_cast<double>(x[b2 + i]) * y[b2 + i];
                                 s3 += static_cast<double>(x[b3 + i]) * y[b3 + i];
                               }
                             }
                             a[c] = s0;
                             a[c + 1] = s1;
                             a[c + 2] = s2;
                             a[c + 3] = s3;
                             continue;
                           }
                           for (int q = 0; q < side; ++q) {
                             double sum = 0.0;
                             for (std::size_t r = r0[q]; r < r1[q]; ++r) {
                               const int b0 = L.row_start(static_cast<int>(r));
                               for (int i = 0; i < L.nx; ++i) sum += static_cast<double>(x[b0 + i]) * y[b0 + i];
                             }
                             a[c + q] = sum;
                           }
                         }
                       });
  }
};

// The rows of the projection's vector loops, one cell at a time and (KENKA_AVX2_KERNELS) eight:
// the same operations in the same order in each lane (wide_kernels.hpp), so the same bits. The
// max of |r| is exact in any order.

// b = -dx (sum of outward face velocities), x = the last phi, on the fluid cells; zeros elsewhere.
struct SetupRow {
  const float *u, *v0, *v1, *w0, *w1, *phi, *diag;
  float *b, *x;
};
inline void setup_row(const SetupRow& R, double dx, int i, int n) {
  for (; i < n; ++i) {
    const bool fluid = R.diag[i] != 0.0f;
    const double flux = R.u[i + 1] - R.u[i] + R.v1[i] - R.v0[i] + R.w1[i] - R.w0[i];
    R.b[i] = fluid ? static_cast<float>(-dx * flux) : 0.0f;
    R.x[i] = fluid ? R.phi[i] : 0.0f;
  }
}
// x += alpha p, r -= alpha q; returns max(worst, |r|).
inline float update_row(float* x, float* r, const float* p, const float* q, float alpha, int c, int end, float worst) {
  for (; c < end; ++c) {
    x[c] += alpha * p[c];
    r[c] -= alpha * q[c];
    worst = std::max(worst, std::abs(r[c]));
  }
  return worst;
}
// r = b - q; returns max(worst, |r|).
inline float residual_row(float* r, const float* b, const float* q, int c, int end, float worst) {
  for (; c < end; ++c) {
    r[c] = b[c] - q[c];
    worst = std::max(worst, std::abs(r[c]));
  }
  return worst;
}
inline void direction_row(float* p, const float* z, float beta, int c, int end) {
  for (; c < end; ++c) p[c] = z[c] + beta * p[c];
}
// vel -= (phi - phi one cell back) / dx on the open faces.
inline void gradient_row(float* vel, const std::uint8_t* open, const float* phi, int back, float inv_dx, int i, int n) {
  for (; i < n; ++i) {
    const float change = (phi[i] - phi[i - back]) * inv_dx;
    vel[i] = open[i] ? vel[i] - change : vel[i];
  }
}

#if KENKA_AVX2_KERNELS
__attribute__((target("avx2"))) inline float max8(__m256 m) {
  float lanes[8];
  _mm256_storeu_ps(lanes, m);
  float worst = lanes[0];
  for (int l = 1; l < 8; ++l) worst = std::max(worst, lanes[l]);
  return worst;
}
__attribute__((target("avx2"))) inline __m256 abs8(__m256 v) {
  return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), v);
}

__attribute__((target("avx2"))) void setup_row_avx2(const SetupRow& R, double dx, int n) {
  int i = 0;
  const __m256d minus_dx = _mm256_set1_pd(-dx);
  for (; i + 8 <= n; i += 8) {
    const __m256 flux = _mm256_sub_ps(
        _mm256_add_ps(_mm256_sub_ps(_mm256_add_ps(_mm256_sub_ps(_mm256_loadu_ps(R.u + i + 1), _mm256_loadu_ps(R.u + i)),
                                                  _mm256_loadu_ps(R.v1 + i)),
                                    _mm256_loadu_ps(R.v0 + i)),
                      _mm256_loadu_ps(R.w1 + i)),
        _mm256_loadu_ps(R.w0 + i));
    const __m128 lo = _mm256_cvtpd_ps(_mm256_mul_pd(minus_dx, _mm256_cvtps_pd(_mm256_castps256_ps128(flux))));
    const __m128 hi = _mm256_cvtpd_ps(_mm256_mul_pd(minus_dx, _mm256_cvtps_pd(_mm256_extractf128_ps(flux, 1))));
    const __m256 fluid = _mm256_cmp_ps(_mm256_loadu_ps(R.diag + i), _mm256_setzero_ps(), _CMP_NEQ_UQ);
    _mm256_storeu_ps(R.b + i, _mm256_and_ps(fluid, _mm256_set_m128(hi, lo)));
    _mm256_storeu_ps(R.x + i, _mm256_and_ps(fluid, _mm256_loadu_ps(R.phi + i)));
  }
  setup_row(R, dx, i, n);
}

__attribute__((target("avx2"))) float update_row_avx2(float* x, float* r, const float* p, const float* q, float alpha,
                                                      int c, int end, float worst) {
  const __m256 a = _mm256_set1_ps(alpha);
  __m256 m = _mm256_set1_ps(worst);
  for (; c + 8 <= end; c += 8) {
    _mm256_storeu_ps(x + c, _mm256_add_ps(_mm256_loadu_ps(x + c), _mm256_mul_ps(a, _mm256_loadu_ps(p + c))));
    const __m256 rc = _mm256_sub_ps(_mm256_loadu_ps(r + c), _mm256_mul_ps(a, _mm256_loadu_ps(q + c)));
    _mm256_storeu_ps(r + c, rc);
    m = _mm256_max_ps(abs8(rc), m);
  }
  return update_row(x, r, p, q, alpha, c, end, max8(m));
}

__attribute__((target("avx2"))) float residual_row_avx2(float* r, const float* b, const float* q, int c, int end,
                                                        float worst) {
  __m256 m = _mm256_set1_ps(worst);
  for (; c + 8 <= end; c += 8) {
    const __m256 rc = _mm256_sub_ps(_mm256_loadu_ps(b + c), _mm256_loadu_ps(q + c));
    _mm256_storeu_ps(r + c, rc);
    m = _mm256_max_ps(abs8(rc), m);
  }
  return residual_row(r, b, q, c, end, max8(m));
}

__attribute__((target("avx2"))) void direction_row_avx2(float* p, const float* z, float beta, int c, int end) {
  const __m256 bt = _mm256_set1_ps(beta);
  for (; c + 8 <= end; c += 8) {
    _mm256_storeu_ps(p + c, _mm256_add_ps(_mm256_loadu_ps(z + c), _mm256_mul_ps(bt, _mm256_loadu_ps(p + c))));
  }
  direction_row(p, z, beta, c, end);
}

__attribute__((target("avx2"))) void gradient_row_avx2(float* vel, const std::uint8_t* open, const float* phi, int back,
                                                       float inv_dx, int n) {
  const __m256 s = _mm256_set1_ps(inv_dx);
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 change = _mm256_mul_ps(_mm256_sub_ps(_mm256_loadu_ps(phi + i), _mm256_loadu_ps(phi + i - back)), s);
    std::uint64_t bytes;
    std::memcpy(&bytes, open + i, 8);
    const __m256i flags = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(bytes)));
    const __m256 is_open = _mm256_castsi256_ps(_mm256_cmpgt_epi32(flags, _mm256_setzero_si256()));
    const __m256 v = _mm256_loadu_ps(vel + i);
    _mm256_storeu_ps(vel + i, _mm256_blendv_ps(v, _mm256_sub_ps(v, change), is_open));
  }
  gradient_row(vel, open, phi, back, inv_dx, i, n);
}
#endif

}  // namespace

namespace {

// One projection on the finest level, in the steps of project_wind: the set-up of b = -dx^2 div u*
// and x (the last phi) with the first residual, the solve, u <- u - grad(phi), and the pressure
// kept. The solver's vectors are the structure's, kept with it: zeroed when it is built, and
// since only the fluid cells are ever written, the ghosts and solid cells stay zero. Named by
// reference: the helper threads' loops must see the caller's.
struct ProjectionSolve {
  const WindGridModel& g;
  WindGridState& s;
  const WindSolverSettings& settings;
  Cached& structure;
  Multigrid& mg;
  const PoissonLevel& L;
  const double dx;
  const std::size_t n;
  std::vector<float>&b, &x, &r, &z, &p, &q;
  const int threads;
  const bool wide;
  RowLoop loop;

  ProjectionSolve(const WindGridModel& grid, WindGridState& state, const WindSolverSettings& solver, Cached& cached)
      : g(grid),
        s(state),
        settings(solver),
        structure(cached),
        mg(cached.mg),
        L(cached.mg.finest()),
        dx(grid.dx_m),
        n(L.size()),
        b(cached.work[0]),
        x(cached.work[1]),
        r(cached.work[2]),
        z(cached.work[3]),
        p(cached.work[4]),
        q(cached.work[5]),
        threads(solver.threads),
        wide(solver.wide_kernels && wide_kernels_available()),
        loop(L, solver.threads) {}

  int row(int r_index) const { return L.row_start(r_index); }

  // b = -dx^2 div u* = -dx * (sum of outward face velocities); x = the last phi. Solid cells get
  // zeros, which they hold anyway: a loop without branches.
  void setup_rows(int r0, int r1) {
    for (int rr = r0; rr < r1; ++rr) {
      const int j = rr % g.ny, k = rr / g.ny;
      const float* u = s.u.data() + u_index(g, 0, j, k);
      const float *v0 = s.v.data() + v_index(g, 0, j, k), *v1 = s.v.data() + v_index(g, 0, j + 1, k);
      const float *w0 = s.w.data() + w_index(g, 0, j, k), *w1 = s.w.data() + w_index(g, 0, j, k + 1);
      const float* phi = s.pressure.data() + g.cell(0, j, k);
      const int c0 = L.at(0, j, k);
      const SetupRow R{u, v0, v1, w0, w1, phi, L.diag.data() + c0, b.data() + c0, x.data() + c0};
#if KENKA_AVX2_KERNELS
      if (wide) {
        setup_row_avx2(R, dx, g.nx);
        continue;
      }
#endif
      setup_row(R, dx, 0, g.nx);
    }
  }

  // The mean over the fluid cells, taken off where the system is singular (in chunk order).
  void remove_mean(std::vector<float>& v) {
    if (!structure.closed) return;
    double sum = 0.0;
    for (std::size_t c = 0; c < n; ++c) sum += L.diag[c] > 0.0f ? v[c] : 0.0f;
    const float mean = static_cast<float>(sum / L.fluid_cells);
    for (std::size_t c = 0; c < n; ++c) {
      if (L.diag[c] > 0.0f) v[c] -= mean;
    }
  }

  // r = b - A x over rows [r0, r1); returns max(m, max |r|).
  float residual_rows(int r0, int r1, float m) {
    apply_poisson(L, x.data(), q.data(), r0, r1, wide);
    for (int rr = r0; rr < r1; ++rr) {
#if KENKA_AVX2_KERNELS
      if (wide) {
        m = residual_row_avx2(r.data(), b.data(), q.data(), row(rr), row(rr) + L.nx, m);
        continue;
      }
#endif
      m = residual_row(r.data(), b.data(), q.data(), row(rr), row(rr) + L.nx, m);
    }
    return m;
  }

  // r = b - A x, and max |r| (in loop.max_b())
  void residual() {
    loop.run([&](int r0, int r1, double&, double& worst) { worst = residual_rows(r0, r1, 0.0f); });
  }

  // The set-up and the first residual.
  void set_up() {
    if (threads <= 1 && !structure.closed) {
      // On one thread, with no mean to take off b between them, the set-up and the first residual
      // go in one pass over the planes, the residual a plane behind (it reads x a plane either
      // way), so that it finds the planes it reads still in the cache: the same values, without
      // reading b and x back from memory.
      float worst = 0.0f;
      for (int k = 0; k <= g.nz; ++k) {
        if (k < g.nz) setup_rows(k * g.ny, (k + 1) * g.ny);
        if (k > 0) worst = residual_rows((k - 1) * g.ny, k * g.ny, worst);
      }
      loop.set_max_b(worst);
    } else {
      loop.run([&](int r0, int r1, double&, double&) { setup_rows(r0, r1); });
      remove_mean(b);  // the net flux into a closed box is zero up to rounding
      residual();
    }
  }

  // Returns the iterations taken to bring max |r| within r_stop.
  int jacobi(double r_stop) {
    int it = 0;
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
    return it;
  }

  int conjugate_gradients(double r_stop) {
    int it = 0;
    const bool multigrid = settings.method == WindSolverSettings::Method::MultigridCG;
    // z = M^-1 r, and r . z
    auto precondition = [&]() {
      if (multigrid) {
        mg.precondition(r.data(), z.data(), threads, wide);
      } else {
        for (std::size_t c = 0; c < n; ++c) z[c] = r[c] * L.inv_diag[c];
      }
      remove_mean(z);
      loop.dot(r.data(), z.data(), [](int, int) {});
      return loop.sum_a();
    };
    double rz = precondition();
    // p = z, by taking z's vector (the next precondition writes every row of z again, and the
    // ghost cells of both are zeros): a copy of the whole grid saved.
    p.swap(z);
    for (it = 1; it <= settings.max_iterations; ++it) {
      loop.dot(p.data(), q.data(), [&](int r0, int r1) { apply_poisson(L, p.data(), q.data(), r0, r1, wide); });
      const double pq = loop.sum_a();
      if (!(pq > 0.0)) break;  // converged to the float precision already
      const float alpha = static_cast<float>(rz / pq);
      loop.run([&](int r0, int r1, double&, double& worst) {
        float m = 0.0f;
        for (int rr = r0; rr < r1; ++rr) {
#if KENKA_AVX2_KERNELS
          if (wide) {
            m = update_row_avx2(x.data(), r.data(), p.data(), q.data(), alpha, row(rr), row(rr) + L.nx, m);
            continue;
          }
#endif
          m = update_row(x.data(), r.data(), p.data(), q.data(), alpha, row(rr), row(rr) + L.nx, m);
        }
        worst = m;
      });
      if (loop.max_b() <= r_stop) break;
      const double rz_new = precondition();
      const float beta = static_cast<float>(rz_new / rz);
      rz = rz_new;
      loop.run([&](int r0, int r1, double&, double&) {
        for (int rr = r0; rr < r1; ++rr) {
#if KENKA_AVX2_KERNELS
          if (wide) {
            direction_row_avx2(p.data(), z.data(), beta, row(rr), row(rr) + L.nx);
            continue;
          }
#endif
          direction_row(p.data(), z.data(), beta, row(rr), row(rr) + L.nx);
        }
      });
    }
    return it;
  }

  void subtract_gradient() {
    // u <- u - grad(phi) on the open faces; phi = 0 outside the grid (the ghosts).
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
#if KENKA_AVX2_KERNELS
                             if (wide) {
                               gradient_row_avx2(row, row_open, phi, d, inv_dx, sx);
                               continue;
                             }
#endif
                             gradient_row(row, row_open, phi, d, inv_dx, 0, sx);
                           }
                         });
    }
  }

  void keep_pressure() {
    // The pressure kept for the next step's warm start: phi plus a rough A^-1 r (the multigrid's
    // next level for its smooth part, a Jacobi step for the rest). The divergence r this step
    // leaves (up to the tolerance) stays in the wind and comes back in the next step's b, which
    // phi alone does not answer: started from phi, the accepted leftovers add up and the start
    // swings from step to step. The weights were measured on the standard match's wind
    // (bench/RESULTS.md, session 21); a closed box, solved up to a constant, keeps phi as it is.
    if (settings.warm_start == WindSolverSettings::WarmStart::WithLeftover && !structure.closed) {
      mg.leftover_guess(r.data(), x.data(), s.pressure.data(), kLeftoverCoarseWeight, kLeftoverJacobiWeight, threads,
                        wide);
      return;
    }
    loop.run([&](int r0, int r1, double&, double&) {
      for (int rr = r0; rr < r1; ++rr) {
        const int j = rr % g.ny, k = rr / g.ny;
        std::copy_n(x.data() + L.at(0, j, k), g.nx, s.pressure.data() + g.cell(0, j, k));  // a row each side
      }
    });
  }
};

}  // namespace

int project_wind(const WindGridModel& g, const WindInflow& inflow, WindGridState& s, const WindSolverSettings& settings,
                 WindWorkspace& workspace) {
  Cached& structure = structure_for(g, inflow_faces(g, inflow), workspace);
  if (structure.mg.finest().fluid_cells == 0) return 0;
  ProjectionSolve solve(g, s, settings, structure);
  solve.set_up();
  // Stop when |div u| dx / U <= tolerance everywhere: |r| = dx^2 |div u|.
  const double r_stop = settings.divergence_tolerance * g.dx_m * reference_speed(g, inflow);
  int it = 0;
  if (solve.loop.max_b() > r_stop) {
    it = settings.method == WindSolverSettings::Method::Jacobi ? solve.jacobi(r_stop)
                                                               : solve.conjugate_gradients(r_stop);
  }
  solve.subtract_gradient();
  solve.keep_pressure();
  return it;
}

}  // namespace kenka::detail
