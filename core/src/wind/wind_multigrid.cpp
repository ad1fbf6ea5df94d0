#include <algorithm>

#include "platform/parallel_chunks.hpp"
#include "platform/wide_kernels.hpp"
#include "wind/wind_poisson.hpp"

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

namespace {

// Coarse right-hand side from the fine residual. The coarse system is the rediscretised one at
// twice the spacing; with A = dx^2 (-Laplacian) at each level, b_coarse = 4 * mean of the
// children's residuals = (sum over children) / 2. Piecewise-constant prolongation, its
// transpose (up to that factor) as restriction: the cycle stays symmetric.
constexpr float kRestrictScale = 0.5f;

// One row of apply_poisson from cell c to c + n.
inline void poisson_row(const float* x, const float* diag, float* y, int c, int n, int sx, int sxy) {
  for (const int end = c + n; c < end; ++c) {
    const float sum = x[c - 1] + x[c + 1] + x[c - sx] + x[c + sx] + x[c - sxy] + x[c + sxy];
    y[c] = diag[c] > 0.0f ? diag[c] * x[c] - sum : 0.0f;
  }
}

// One row of a Gauss-Seidel colour: every other cell from c, up to end.
inline void smooth_row(float* x, const float* b, const float* inv, int c, int end, int sx, int sxy) {
  for (; c < end; c += 2) {
    const float sum = x[c - 1] + x[c + 1] + x[c - sx] + x[c + sx] + x[c - sxy] + x[c + sxy];
    x[c] = inv[c] * (b[c] + sum);  // inv = 0 on solid cells keeps them at zero
  }
}

// The first colour of a sweep from x = 0, cells c to end of a row whose first cell of the colour
// is `first`: its cells become inv (b + 0), the sum of six zero neighbours being +0 (so the value
// smooth_row would give), and the other colour's cells 0; no neighbour is read.
inline void start_row(float* x, const float* b, const float* inv, int c, int first, int end) {
  for (; c < end; ++c) x[c] = ((c - first) & 1) == 0 ? inv[c] * (b[c] + 0.0f) : 0.0f;
}

#if KENKA_AVX2_KERNELS
// The same two eight cells at a time (wide_kernels.hpp: each lane does the plain loop's
// operations in its order). The Gauss-Seidel row works out all eight cells and keeps only its
// colour's; the other colour's are not changed in its pass, so their values, read as
// neighbours, are the old ones either way. `alone`: no other thread works on the level, so the
// other colour's cells may be stored back as they were (a blend and a plain store). Otherwise
// another thread may be writing this colour's cells in the rows around and reading the other
// colour's: the neighbours are read by masked loads, only the colour's lanes (whose neighbours
// are all of the other colour), and a masked store leaves the other colour's cells untouched
// (several times slower on some CPUs: AMD Zen 3 microcodes it).
__attribute__((target("avx2"))) inline __m256 stencil_sum8(const float* x, int c, int sx, int sxy) {
  __m256 sum = _mm256_add_ps(_mm256_loadu_ps(x + c - 1), _mm256_loadu_ps(x + c + 1));
  sum = _mm256_add_ps(sum, _mm256_loadu_ps(x + c - sx));
  sum = _mm256_add_ps(sum, _mm256_loadu_ps(x + c + sx));
  sum = _mm256_add_ps(sum, _mm256_loadu_ps(x + c - sxy));
  return _mm256_add_ps(sum, _mm256_loadu_ps(x + c + sxy));
}
// The same read in the lanes of `mask` only (the others' sums are not used).
__attribute__((target("avx2"))) inline __m256 stencil_sum8_masked(const float* x, int c, int sx, int sxy,
                                                                  __m256i mask) {
  __m256 sum = _mm256_add_ps(_mm256_maskload_ps(x + c - 1, mask), _mm256_maskload_ps(x + c + 1, mask));
  sum = _mm256_add_ps(sum, _mm256_maskload_ps(x + c - sx, mask));
  sum = _mm256_add_ps(sum, _mm256_maskload_ps(x + c + sx, mask));
  sum = _mm256_add_ps(sum, _mm256_maskload_ps(x + c - sxy, mask));
  return _mm256_add_ps(sum, _mm256_maskload_ps(x + c + sxy, mask));
}

__attribute__((target("avx2"))) void poisson_row_avx2(const float* x, const float* diag, float* y, int c, int n, int sx,
                                                      int sxy) {
  const int end = c + n;
  for (; c + 8 <= end; c += 8) {
    const __m256 d = _mm256_loadu_ps(diag + c);
    const __m256 v = _mm256_sub_ps(_mm256_mul_ps(d, _mm256_loadu_ps(x + c)), stencil_sum8(x, c, sx, sxy));
    _mm256_storeu_ps(y + c, _mm256_and_ps(_mm256_cmp_ps(d, _mm256_setzero_ps(), _CMP_GT_OQ), v));
  }
  poisson_row(x, diag, y, c, end - c, sx, sxy);
}

// `first`: the row's first cell of the colour, c0 or c0 + 1.
__attribute__((target("avx2"))) void smooth_row_avx2(float* x, const float* b, const float* inv, int c0, int first,
                                                     int n, int sx, int sxy, bool alone) {
  const __m256i mask =
      first == c0 ? _mm256_setr_epi32(-1, 0, -1, 0, -1, 0, -1, 0) : _mm256_setr_epi32(0, -1, 0, -1, 0, -1, 0, -1);
  const int end = c0 + n;
  int c = c0;
  // A row's values are all worked out before any is stored, up to eight blocks at a time: a
  // block's loads of its neighbours one cell either way would otherwise overlap the store of
  // the block before, which the CPU cannot forward to them, and each would wait for it.
  constexpr int kBlocks = 8;
  __m256 v[kBlocks];
  while (c + 8 <= end) {
    int blocks = 0;
    for (; blocks < kBlocks && c + 8 * (blocks + 1) <= end; ++blocks) {
      const int at = c + 8 * blocks;
      const __m256 sum = alone ? stencil_sum8(x, at, sx, sxy) : stencil_sum8_masked(x, at, sx, sxy, mask);
      v[blocks] = _mm256_mul_ps(_mm256_loadu_ps(inv + at), _mm256_add_ps(_mm256_loadu_ps(b + at), sum));
      if (alone) v[blocks] = _mm256_blendv_ps(_mm256_loadu_ps(x + at), v[blocks], _mm256_castsi256_ps(mask));
    }
    for (int q = 0; q < blocks; ++q) {
      if (alone) {
        _mm256_storeu_ps(x + c + 8 * q, v[q]);
      } else {
        _mm256_maskstore_ps(x + c + 8 * q, mask, v[q]);
      }
    }
    c += 8 * blocks;
  }
  smooth_row(x, b, inv, c + (first - c0), end, sx, sxy);
}

// start_row eight cells at a time; `first` as for smooth_row_avx2.
__attribute__((target("avx2"))) void start_row_avx2(float* x, const float* b, const float* inv, int c0, int first,
                                                    int n) {
  const __m256 mask = _mm256_castsi256_ps(first == c0 ? _mm256_setr_epi32(-1, 0, -1, 0, -1, 0, -1, 0)
                                                      : _mm256_setr_epi32(0, -1, 0, -1, 0, -1, 0, -1));
  const int end = c0 + n;
  int c = c0;
  for (; c + 8 <= end; c += 8) {
    const __m256 v =
        _mm256_mul_ps(_mm256_loadu_ps(inv + c), _mm256_add_ps(_mm256_loadu_ps(b + c), _mm256_setzero_ps()));
    _mm256_storeu_ps(x + c, _mm256_and_ps(mask, v));
  }
  start_row(x, b, inv, c, first, end);
}
#endif

// The grid transfers of one row. Restriction: each coarse cell of `pairs` with all eight
// children (the four child rows' cells 2I and 2I + 1) sums them in the order child row 0 even,
// odd, row 1 even, odd, ... from +0. Correction: each fine cell of a row gets its coarse
// parent's value (i / 2) added, solid cells (diag 0) none.
inline void restrict_row(const float* const child[4], const float* diag, float* out, int I, int pairs) {
  for (; I < pairs; ++I) {
    const int i = 2 * I;
    const float sum = 0.0f + child[0][i] + child[0][i + 1] + child[1][i] + child[1][i + 1] + child[2][i] +
                      child[2][i + 1] + child[3][i] + child[3][i + 1];
    out[I] = diag[I] > 0.0f ? kRestrictScale * sum : 0.0f;
  }
}
inline void correct_row(float* row, const float* coarse, const float* diag, int i, int n) {
  for (; i < n; ++i) row[i] = diag[i] > 0.0f ? row[i] + coarse[i / 2] : row[i];
}
// The leftover's guess on one row: each fluid cell's x plus coarse_weight times its parent's
// value plus jacobi_weight times its own r / diag, into `out` (x itself elsewhere: zero).
inline void guess_row(float* out, const float* x, const float* coarse, const float* inv, const float* r, float cw,
                      float jw, int i, int n) {
  for (; i < n; ++i) {
    const float add = cw * coarse[i / 2] + jw * (inv[i] * r[i]);
    out[i] = inv[i] > 0.0f ? x[i] + add : x[i];
  }
}
#if KENKA_AVX2_KERNELS
// The same eight coarse (fine) cells at a time, each lane the plain loop's operations in order.
__attribute__((target("avx2"))) void restrict_row_avx2(const float* const child[4], const float* diag, float* out,
                                                       int pairs) {
  int I = 0;
  for (; I + 8 <= pairs; I += 8) {
    __m256 sum = _mm256_setzero_ps();
    for (int q = 0; q < 4; ++q) {
      const __m256 lo = _mm256_loadu_ps(child[q] + 2 * I), hi = _mm256_loadu_ps(child[q] + 2 * I + 8);
      // Even and odd cells of the sixteen: within each 128-bit half, then the halves in order.
      const __m256 even =
          _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(lo, hi, 0x88)), 0xD8));
      const __m256 odd =
          _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(lo, hi, 0xDD)), 0xD8));
      sum = _mm256_add_ps(_mm256_add_ps(sum, even), odd);
    }
    const __m256 fluid = _mm256_cmp_ps(_mm256_loadu_ps(diag + I), _mm256_setzero_ps(), _CMP_GT_OQ);
    _mm256_storeu_ps(out + I, _mm256_and_ps(fluid, _mm256_mul_ps(_mm256_set1_ps(kRestrictScale), sum)));
  }
  restrict_row(child, diag, out, I, pairs);
}
__attribute__((target("avx2"))) void correct_row_avx2(float* row, const float* coarse, const float* diag, int n) {
  const __m256i parent = _mm256_setr_epi32(0, 0, 1, 1, 2, 2, 3, 3);
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 c = _mm256_permutevar8x32_ps(_mm256_castps128_ps256(_mm_loadu_ps(coarse + i / 2)), parent);
    const __m256 x = _mm256_loadu_ps(row + i);
    const __m256 fluid = _mm256_cmp_ps(_mm256_loadu_ps(diag + i), _mm256_setzero_ps(), _CMP_GT_OQ);
    _mm256_storeu_ps(row + i, _mm256_blendv_ps(x, _mm256_add_ps(x, c), fluid));
  }
  correct_row(row, coarse, diag, i, n);
}
__attribute__((target("avx2"))) void guess_row_avx2(float* out, const float* x, const float* coarse, const float* inv,
                                                    const float* r, float cw, float jw, int n) {
  const __m256i parent = _mm256_setr_epi32(0, 0, 1, 1, 2, 2, 3, 3);
  const __m256 vcw = _mm256_set1_ps(cw), vjw = _mm256_set1_ps(jw);
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 c = _mm256_permutevar8x32_ps(_mm256_castps128_ps256(_mm_loadu_ps(coarse + i / 2)), parent);
    const __m256 w = _mm256_loadu_ps(inv + i);
    const __m256 add =
        _mm256_add_ps(_mm256_mul_ps(vcw, c), _mm256_mul_ps(vjw, _mm256_mul_ps(w, _mm256_loadu_ps(r + i))));
    const __m256 xi = _mm256_loadu_ps(x + i);
    const __m256 fluid = _mm256_cmp_ps(w, _mm256_setzero_ps(), _CMP_GT_OQ);
    _mm256_storeu_ps(out + i, _mm256_blendv_ps(xi, _mm256_add_ps(xi, add), fluid));
  }
  guess_row(out, x, coarse, inv, r, cw, jw, i, n);
}
#endif

}  // namespace

void apply_poisson(const PoissonLevel& L, const float* x, float* y, int row_begin, int row_end, bool wide) {
  const float* diag = L.diag.data();
  for (int r = row_begin; r < row_end; ++r) {
#if KENKA_AVX2_KERNELS
    if (wide) {
      poisson_row_avx2(x, diag, y, L.row_start(r), L.nx, L.sx, L.sxy);
      continue;
    }
#endif
    (void)wide;
    poisson_row(x, diag, y, L.row_start(r), L.nx, L.sx, L.sxy);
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

// Whether the level's loops run on this thread alone (as for_rows decides).
bool alone_on(const PoissonLevel& L, int threads) {
  return threads <= 1 || row_chunks(L) < 8;
}

// One colour of a Gauss-Seidel sweep over rows [r0, r1): cells with (i + j + k) % 2 == colour;
// they read only the other colour, so any order (and any thread split) gives the same result.
// `from_zero`: x is zero everywhere before (the cycle's first half-sweep), so the other colour's
// cells are set to zero as well and no neighbour need be read.
void colour_rows(const PoissonLevel& L, float* x, const float* b, int colour, int r0, int r1, bool wide, bool alone,
                 bool from_zero) {
  const float* inv = L.inv_diag.data();
  for (int r = r0; r < r1; ++r) {
    const int j = r % L.ny, k = r / L.ny;
    const int c0 = L.row_start(r), first = c0 + ((j + k + colour) & 1);
#if KENKA_AVX2_KERNELS
    if (wide) {
      if (from_zero) {
        start_row_avx2(x, b, inv, c0, first, L.nx);
      } else {
        smooth_row_avx2(x, b, inv, c0, first, L.nx, L.sx, L.sxy, alone);
      }
      continue;
    }
#endif
    if (from_zero) {
      start_row(x, b, inv, c0, first, c0 + L.nx);
    } else {
      smooth_row(x, b, inv, first, c0 + L.nx, L.sx, L.sxy);
    }
  }
}

void smooth_colour(const PoissonLevel& L, float* x, const float* b, int colour, int threads, bool wide,
                   bool from_zero = false) {
  const bool alone = alone_on(L, threads);
  for_rows(L, threads, [&](int r0, int r1) { colour_rows(L, x, b, colour, r0, r1, wide, alone, from_zero); });
}

// A sweep of both colours, `first` and then the other, with the values two passes would give.
// On a level this thread has to itself, in one pass over the planes: plane k of the second
// colour right after plane k + 1 of the first. The second colour on plane k reads the first's new
// values on planes k - 1 to k + 1, all made by then, and the first colour on plane k + 1 reads the
// second's old values on planes k to k + 2, none changed yet; the planes between are still in the
// cache when the second colour reads them.
void smooth_pair(const PoissonLevel& L, float* x, const float* b, int first, int threads, bool wide, bool from_zero) {
  if (!alone_on(L, threads)) {
    smooth_colour(L, x, b, first, threads, wide, from_zero);
    smooth_colour(L, x, b, 1 - first, threads, wide);
    return;
  }
  const int ny = L.ny;
  for (int k = 0; k <= L.nz; ++k) {
    if (k < L.nz) colour_rows(L, x, b, first, k * ny, (k + 1) * ny, wide, true, from_zero);
    if (k > 0) colour_rows(L, x, b, 1 - first, (k - 1) * ny, k * ny, wide, true, false);
  }
}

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

void Multigrid::restrict_onto_next(int l, const float* fine_r, int threads, bool wide) {
  const PoissonLevel& P = levels_[l].poisson;
  Level& C = levels_[l + 1];
  const PoissonLevel& Q = C.poisson;
  // Each coarse cell sums its (up to) eight children, z then y then x, from 0: the children's
  // rows found once per coarse row.
  for_rows(Q, threads, [&](int r0, int r1) {
    for (int r = r0; r < r1; ++r) {
      const int J = r % Q.ny, K = r / Q.ny;
      const float* child[4];
      int rows = 0;
      for (int dk = 0; dk < 2; ++dk) {
        for (int dj = 0; dj < 2; ++dj) {
          if (2 * J + dj < P.ny && 2 * K + dk < P.nz) child[rows++] = fine_r + P.at(0, 2 * J + dj, 2 * K + dk);
        }
      }
      const int c0 = Q.at(0, J, K);
      const int pairs = rows == 4 ? P.nx / 2 : 0;  // coarse cells with all eight children
#if KENKA_AVX2_KERNELS
      if (wide) {
        restrict_row_avx2(child, Q.diag.data() + c0, C.b.data() + c0, pairs);
      } else
#endif
      {
        restrict_row(child, Q.diag.data() + c0, C.b.data() + c0, 0, pairs);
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
}

void Multigrid::cycle(int l, int threads, bool wide, const float* b, float* x) {
  Level& L = levels_[l];
  const PoissonLevel& P = L.poisson;
  if (l + 1 == static_cast<int>(levels_.size())) {
    std::fill(x, x + P.size(), 0.0f);
    // The coarsest level (a few cells a side): symmetric Gauss-Seidel sweeps all but solve it.
    constexpr int kSweeps = 8;
    for (int s = 0; s < kSweeps; ++s) {
      smooth_colour(P, x, b, 0, 1, wide);
      smooth_colour(P, x, b, 1, 1, wide);
    }
    for (int s = 0; s < kSweeps; ++s) {
      smooth_colour(P, x, b, 1, 1, wide);
      smooth_colour(P, x, b, 0, 1, wide);
    }
    return;
  }
  // From x = 0 (the ghost cells, never written, stay so): red then black.
  smooth_pair(P, x, b, 0, threads, wide, true);
  // Residual, restricted onto the next level.
  Level& C = levels_[l + 1];
  const PoissonLevel& Q = C.poisson;
  for_rows(P, threads, [&](int r0, int r1) {
    apply_poisson(P, x, L.r.data(), r0, r1, wide);
    for (int r = r0; r < r1; ++r) {
      const int c0 = P.row_start(r);
      for (int c = c0; c < c0 + P.nx; ++c) L.r[c] = b[c] - L.r[c];
    }
  });
  restrict_onto_next(l, L.r.data(), threads, wide);
  cycle(l + 1, threads, wide, C.b.data(), C.x.data());
  // Coarse correction, then the smoothing in the reverse order.
  for_rows(P, threads, [&](int r0, int r1) {
    for (int r = r0; r < r1; ++r) {
      const int j = r % P.ny, k = r / P.ny;
      const int c0 = P.row_start(r);
      const float* coarse = C.x.data() + Q.at(0, j / 2, k / 2);
      const float* diag = P.diag.data() + c0;
      float* row = x + c0;
#if KENKA_AVX2_KERNELS
      if (wide) {
        correct_row_avx2(row, coarse, diag, P.nx);
        continue;
      }
#endif
      correct_row(row, coarse, diag, 0, P.nx);
    }
  });
  smooth_pair(P, x, b, 1, threads, wide, false);
}

void Multigrid::precondition(const float* r, float* z, int threads, bool wide) {
  cycle(0, threads, wide, r, z);
}

void Multigrid::leftover_guess(const float* r, const float* x, float* out, float coarse_weight, float jacobi_weight,
                               int threads, bool wide) {
  const PoissonLevel& P = levels_.front().poisson;
  const float* inv = P.inv_diag.data();
  if (levels_.size() < 2) {  // no coarser level (a grid of 4 cells a side or fewer): the Jacobi step alone
    const std::vector<float> none(P.nx, 0.0f);
    for (int row = 0; row < P.rows(); ++row) {
      const int c0 = P.row_start(row);
      guess_row(out + row * P.nx, x + c0, none.data(), inv + c0, r + c0, 0.0f, jacobi_weight, 0, P.nx);
    }
    return;
  }
  Level& C = levels_[1];
  const PoissonLevel& Q = C.poisson;
  restrict_onto_next(0, r, threads, wide);
  cycle(1, threads, wide, C.b.data(), C.x.data());
  for_rows(P, threads, [&](int r0, int r1) {
    for (int row = r0; row < r1; ++row) {
      const int j = row % P.ny, k = row / P.ny;
      const int c0 = P.row_start(row);
      const float* coarse = C.x.data() + Q.at(0, j / 2, k / 2);
#if KENKA_AVX2_KERNELS
      if (wide) {
        guess_row_avx2(out + row * P.nx, x + c0, coarse, inv + c0, r + c0, coarse_weight, jacobi_weight, P.nx);
        continue;
      }
#endif
      guess_row(out + row * P.nx, x + c0, coarse, inv + c0, r + c0, coarse_weight, jacobi_weight, 0, P.nx);
    }
  });
}

}  // namespace kenka::detail
