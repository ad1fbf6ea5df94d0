#include <algorithm>

#include "parallel_chunks.hpp"
#include "wind_poisson.hpp"

namespace kenka::detail {

PoissonLevel make_poisson_level(int nx, int ny, int nz, const std::vector<std::uint8_t>& fluid, const OpenSides& open) {
  PoissonLevel L;
  L.nx = nx;
  L.ny = ny;
  L.nz = nz;
  L.sx = nx + 2;
  L.sxy = L.sx * (ny + 2);
  L.diag.assign(static_cast<std::size_t>(L.sxy) * (nz + 2), 0.0f);
  L.inv_diag.assign(L.diag.size(), 0.0f);
  auto is_fluid = [&](int i, int j, int k) { return fluid[i + nx * (j + ny * k)] != 0; };
  static constexpr int d[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  const int n[3] = {nx, ny, nz};
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        if (!is_fluid(i, j, k)) continue;
        const int idx[3] = {i, j, k};
        int count = 0;
        for (int f = 0; f < 6; ++f) {
          const int a = i + d[f][0], b = j + d[f][1], c = k + d[f][2];
          const int along = f / 2, q = idx[along] + d[f][along];
          if (q < 0 || q >= n[along]) {
            count += open[f] ? 1 : 0;
          } else {
            count += is_fluid(a, b, c) ? 1 : 0;
          }
        }
        // A fluid cell walled in on all sides has nothing to solve: it stays at zero.
        if (count == 0) continue;
        L.diag[L.at(i, j, k)] = static_cast<float>(count);
        L.inv_diag[L.at(i, j, k)] = 1.0f / static_cast<float>(count);
        ++L.fluid_cells;
      }
    }
  }
  return L;
}

void apply_poisson(const PoissonLevel& L, const float* x, float* y, int row_begin, int row_end) {
  const int sx = L.sx, sxy = L.sxy;
  const float* diag = L.diag.data();
  for (int r = row_begin; r < row_end; ++r) {
    const int c0 = L.row_start(r);
    for (int c = c0; c < c0 + L.nx; ++c) {
      const float sum = x[c - 1] + x[c + 1] + x[c - sx] + x[c + sx] + x[c - sxy] + x[c + sxy];
      y[c] = diag[c] > 0.0f ? diag[c] * x[c] - sum : 0.0f;
    }
  }
}

namespace {

// Rows are shared out in fixed chunks of about 8 rows of 64 cells; small levels stay on one thread.
int row_chunks(const PoissonLevel& L) {
  return std::max(1, L.rows() * L.nx / 4096);
}

void for_rows(const PoissonLevel& L, int threads, const std::function<void(int, int)>& fn) {
  const int chunks = row_chunks(L);
  parallel_chunks_of(chunks >= 8 ? threads : 1, static_cast<std::size_t>(L.rows()), chunks,
                     [&](std::size_t b, std::size_t e, int) { fn(static_cast<int>(b), static_cast<int>(e)); });
}

// One colour of a Gauss-Seidel sweep: cells with (i + j + k) % 2 == colour; they read only the
// other colour, so any order (and any thread split) gives the same result.
void smooth_colour(const PoissonLevel& L, float* x, const float* b, int colour, int threads) {
  const int sx = L.sx, sxy = L.sxy;
  const float* inv = L.inv_diag.data();
  for_rows(L, threads, [&](int r0, int r1) {
    for (int r = r0; r < r1; ++r) {
      const int j = r % L.ny, k = r / L.ny;
      const int c0 = L.row_start(r);
      for (int c = c0 + ((j + k + colour) & 1); c < c0 + L.nx; c += 2) {
        const float sum = x[c - 1] + x[c + 1] + x[c - sx] + x[c + sx] + x[c - sxy] + x[c + sxy];
        x[c] = inv[c] * (b[c] + sum);  // inv = 0 on solid cells keeps them at zero
      }
    }
  });
}

// Coarse right-hand side from the fine residual. The coarse system is the rediscretised one at
// twice the spacing; with A = dx^2 (-Laplacian) at each level, b_coarse = 4 * mean of the
// children's residuals = (sum over children) / 2. Piecewise-constant prolongation, its
// transpose (up to that factor) as restriction: the cycle stays symmetric.
constexpr float kRestrictScale = 0.5f;

}  // namespace

Multigrid::Multigrid(int nx, int ny, int nz, const std::vector<std::uint8_t>& fluid, const OpenSides& open) {
  std::vector<std::uint8_t> f = fluid;
  for (;;) {
    Level level;
    level.poisson = make_poisson_level(nx, ny, nz, f, open);
    if (!levels_.empty()) {  // the finest level works in the caller's vectors
      level.x.assign(level.poisson.size(), 0.0f);
      level.b.assign(level.poisson.size(), 0.0f);
    }
    level.r.assign(level.poisson.size(), 0.0f);
    levels_.push_back(std::move(level));
    // Coarsen until the longest side has 4 cells (McAdams et al. stop at a few cells); a side
    // already one cell thick stays so (a 2-D grid coarsens in its plane).
    if (std::max({nx, ny, nz}) <= 4) break;
    const int cx = (nx + 1) / 2, cy = (ny + 1) / 2, cz = (nz + 1) / 2;
    std::vector<std::uint8_t> coarse(static_cast<std::size_t>(cx) * cy * cz, 0);
    for (int k = 0; k < nz; ++k) {
      for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
          if (f[i + nx * (j + ny * k)]) coarse[i / 2 + cx * (j / 2 + cy * (k / 2))] = 1;
        }
      }
    }
    f.swap(coarse);
    nx = cx;
    ny = cy;
    nz = cz;
  }
}

void Multigrid::cycle(int l, int threads, const float* b, float* x) {
  Level& L = levels_[l];
  const PoissonLevel& P = L.poisson;
  std::fill(x, x + P.size(), 0.0f);
  if (l + 1 == static_cast<int>(levels_.size())) {
    // The coarsest level (a few cells a side): symmetric Gauss-Seidel sweeps all but solve it.
    constexpr int kSweeps = 8;
    for (int s = 0; s < kSweeps; ++s) {
      smooth_colour(P, x, b, 0, 1);
      smooth_colour(P, x, b, 1, 1);
    }
    for (int s = 0; s < kSweeps; ++s) {
      smooth_colour(P, x, b, 1, 1);
      smooth_colour(P, x, b, 0, 1);
    }
    return;
  }
  smooth_colour(P, x, b, 0, threads);
  smooth_colour(P, x, b, 1, threads);
  // Residual, restricted onto the next level.
  Level& C = levels_[l + 1];
  const PoissonLevel& Q = C.poisson;
  for_rows(P, threads, [&](int r0, int r1) {
    apply_poisson(P, x, L.r.data(), r0, r1);
    for (int r = r0; r < r1; ++r) {
      const int c0 = P.row_start(r);
      for (int c = c0; c < c0 + P.nx; ++c) L.r[c] = b[c] - L.r[c];
    }
  });
  // Each coarse cell sums its (up to) eight children, z then y then x, from 0: the children's
  // rows found once per coarse row.
  for_rows(Q, threads, [&](int r0, int r1) {
    for (int r = r0; r < r1; ++r) {
      const int J = r % Q.ny, K = r / Q.ny;
      const float* child[4];
      int rows = 0;
      for (int dk = 0; dk < 2; ++dk) {
        for (int dj = 0; dj < 2; ++dj) {
          if (2 * J + dj < P.ny && 2 * K + dk < P.nz) child[rows++] = L.r.data() + P.at(0, 2 * J + dj, 2 * K + dk);
        }
      }
      const int c0 = Q.at(0, J, K);
      const int pairs = rows == 4 ? P.nx / 2 : 0;  // coarse cells with all eight children
      for (int I = 0; I < pairs; ++I) {
        const int i = 2 * I;
        const float sum = 0.0f + child[0][i] + child[0][i + 1] + child[1][i] + child[1][i + 1] + child[2][i] +
                          child[2][i + 1] + child[3][i] + child[3][i + 1];
        C.b[c0 + I] = Q.diag[c0 + I] > 0.0f ? kRestrictScale * sum : 0.0f;
      }
      for (int I = pairs; I < Q.nx; ++I) {
        float sum = 0.0f;
        for (int q = 0; q < rows; ++q) {
          sum += child[q][2 * I];
          if (2 * I + 1 < P.nx) sum += child[q][2 * I + 1];
        }
        C.b[c0 + I] = Q.diag[c0 + I] > 0.0f ? kRestrictScale * sum : 0.0f;
      }
    }
  });
  cycle(l + 1, threads, C.b.data(), C.x.data());
  // Coarse correction, then the smoothing in the reverse order.
  for_rows(P, threads, [&](int r0, int r1) {
    for (int r = r0; r < r1; ++r) {
      const int j = r % P.ny, k = r / P.ny;
      const int c0 = P.row_start(r);
      const float* coarse = C.x.data() + Q.at(0, j / 2, k / 2);
      const float* diag = P.diag.data() + c0;
      float* row = x + c0;
      for (int i = 0; i < P.nx; ++i) row[i] = diag[i] > 0.0f ? row[i] + coarse[i / 2] : row[i];
    }
  });
  smooth_colour(P, x, b, 1, threads);
  smooth_colour(P, x, b, 0, threads);
}

void Multigrid::precondition(const float* r, float* z, int threads) {
  cycle(0, threads, r, z);
}

}  // namespace kenka::detail
