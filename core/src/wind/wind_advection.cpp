// Semi-Lagrangian advection (Stam, "Stable Fluids", SIGGRAPH 1999): each face velocity takes
// the value found where the flow came from, traced back over dt and read by trilinear
// interpolation; unconditionally stable at any time step. The trace is a single Euler step with
// the face's own velocity (its own component, and the mean of the four nearest faces of each
// other component: the bilinear value there), or, as an option, a midpoint (RK2) step through
// cell-centred velocities; at the wind's Courant numbers (a third of a cell a step) the two
// differ by much less than the interpolation's own smoothing (wind_advection_test.cpp), and the
// Euler trace reads a third as much. The MacCormack option (Selle, Fedkiw, Kim, Liu & Rossignac,
// J. Sci. Comput. 35, 2008) traces the result forward again, takes half the round trip's error
// off, and limits the corrected value to the eight values the first interpolation used, so it
// stays stable.
#include <algorithm>
#include <cmath>

#include "platform/wide_kernels.hpp"
#include "wind/wind_grid_detail.hpp"

namespace kenka::detail {

namespace {

// One staggered component: value (a, b, c) lives at cell-unit position (a + ox, b + oy, c + oz).
struct Lattice {
  const float* f;
  int sx, sy, sz;
  float ox, oy, oz;
};

Lattice lattice(const WindGridModel& g, const WindGridState& s, int axis) {
  if (axis == 0) return {s.u.data(), g.nx + 1, g.ny, g.nz, 0.0f, 0.5f, 0.5f};
  if (axis == 1) return {s.v.data(), g.nx, g.ny + 1, g.nz, 0.5f, 0.0f, 0.5f};
  return {s.w.data(), g.nx, g.ny, g.nz + 1, 0.5f, 0.5f, 0.0f};
}

struct Corner {
  int i0, i1;
  float t;
};
inline Corner corner(float p, int size) {
  const float g = clamp_coordinate(p, 0.0f, static_cast<float>(size - 1));
  const int i = std::max(0, std::min(static_cast<int>(g), size - 2));
  return {i, std::min(i + 1, size - 1), g - static_cast<float>(i)};
}

// Trilinear value at cell-unit position p (clamped to the lattice, as sample_wind does).
template <bool kRange>
inline float sample(const Lattice& L, float px, float py, float pz, float* lo = nullptr, float* hi = nullptr) {
  const Corner x = corner(px - L.ox, L.sx), y = corner(py - L.oy, L.sy), z = corner(pz - L.oz, L.sz);
  const int sxy = L.sx * L.sy;
  const float* r00 = L.f + L.sx * y.i0 + sxy * z.i0;
  const float* r10 = L.f + L.sx * y.i1 + sxy * z.i0;
  const float* r01 = L.f + L.sx * y.i0 + sxy * z.i1;
  const float* r11 = L.f + L.sx * y.i1 + sxy * z.i1;
  const float a = r00[x.i0], b = r00[x.i1], c = r10[x.i0], d = r10[x.i1];
  const float e = r01[x.i0], f = r01[x.i1], gg = r11[x.i0], h = r11[x.i1];
  if constexpr (kRange) {
    *lo = std::min({a, b, c, d, e, f, gg, h});
    *hi = std::max({a, b, c, d, e, f, gg, h});
  }
  const float c00 = a + x.t * (b - a), c10 = c + x.t * (d - c);
  const float c01 = e + x.t * (f - e), c11 = gg + x.t * (h - gg);
  const float c0 = c00 + y.t * (c10 - c00), c1 = c01 + y.t * (c11 - c01);
  return c0 + z.t * (c1 - c0);
}

// sample<false>, with the clamping skipped where the eight corners lie inside the lattice (all
// but the faces next to its edges): the same value either way.
[[gnu::always_inline]] inline float sample_fast(const Lattice& L, float px, float py, float pz) {
  const float gx = px - L.ox, gy = py - L.oy, gz = pz - L.oz;
  if (!(gx >= 0.0f && gy >= 0.0f && gz >= 0.0f && gx < static_cast<float>(L.sx - 1) &&
        gy < static_cast<float>(L.sy - 1) && gz < static_cast<float>(L.sz - 1))) {
    return sample<false>(L, px, py, pz);
  }
  const int i = static_cast<int>(gx), j = static_cast<int>(gy), k = static_cast<int>(gz);
  const float tx = gx - static_cast<float>(i), ty = gy - static_cast<float>(j), tz = gz - static_cast<float>(k);
  const int sxy = L.sx * L.sy;
  const float* r00 = L.f + i + L.sx * j + sxy * k;
  const float* r10 = r00 + L.sx;
  const float* r01 = r00 + sxy;
  const float* r11 = r01 + L.sx;
  const float c00 = r00[0] + tx * (r00[1] - r00[0]), c10 = r10[0] + tx * (r10[1] - r10[0]);
  const float c01 = r01[0] + tx * (r01[1] - r01[0]), c11 = r11[0] + tx * (r11[1] - r11[0]);
  const float c0 = c00 + ty * (c10 - c00), c1 = c01 + ty * (c11 - c01);
  return c0 + tz * (c1 - c0);
}

// The back-trace reads the velocity from cell centres, all three components at once (one set of
// weights for the three): the trace needs a velocity, not the staggered detail; the advected
// component itself is read from its own lattice.
struct Velocity {
  std::vector<float> xyz;  // nx*ny*nz*3, cells per second
  int nx = 0, ny = 0, nz = 0;

  void fill(const WindGridModel& g, const WindGridState& s, int threads) {
    nx = g.nx;
    ny = g.ny;
    nz = g.nz;
    xyz.resize(static_cast<std::size_t>(nx) * ny * nz * 3);
    const float scale = static_cast<float>(0.5 / g.dx_m);
    parallel_chunks(threads, static_cast<std::size_t>(ny) * nz, [&](std::size_t r0, std::size_t r1, int) {
      for (std::size_t r = r0; r < r1; ++r) {
        const int j = static_cast<int>(r) % ny, k = static_cast<int>(r) / ny;
        for (int i = 0; i < nx; ++i) {
          float* o = &xyz[3 * (r * nx + i)];
          o[0] = scale * (s.u[u_index(g, i, j, k)] + s.u[u_index(g, i + 1, j, k)]);
          o[1] = scale * (s.v[v_index(g, i, j, k)] + s.v[v_index(g, i, j + 1, k)]);
          o[2] = scale * (s.w[w_index(g, i, j, k)] + s.w[w_index(g, i, j, k + 1)]);
        }
      }
    });
  }

  inline void at(float px, float py, float pz, float& vx, float& vy, float& vz) const {
    const Corner x = corner(px - 0.5f, nx), y = corner(py - 0.5f, ny), z = corner(pz - 0.5f, nz);
    const float* f = xyz.data();
    const int sxy = nx * ny;
    const int base[4] = {nx * y.i0 + sxy * z.i0, nx * y.i1 + sxy * z.i0, nx * y.i0 + sxy * z.i1,
                         nx * y.i1 + sxy * z.i1};
    float out[3];
    for (int a = 0; a < 3; ++a) {
      float c[4];
      for (int q = 0; q < 4; ++q) {
        const float v0 = f[3 * (base[q] + x.i0) + a], v1 = f[3 * (base[q] + x.i1) + a];
        c[q] = v0 + x.t * (v1 - v0);
      }
      const float c0 = c[0] + y.t * (c[1] - c[0]), c1 = c[2] + y.t * (c[3] - c[2]);
      out[a] = c0 + z.t * (c1 - c0);
    }
    vx = out[0];
    vy = out[1];
    vz = out[2];
  }
};

// The three face arrays and their sizes, for the Euler trace's face velocities, and how far a
// trace goes in cells for a metre a second: `own_step` = dt / dx for a face's own component,
// `mean_step` a quarter of it for the sum of the four faces around it of another (their mean):
// one multiplication a component for the whole trace.
struct Faces {
  const float *u, *v, *w;
  int nx, ny, nz;
  float own_step, mean_step;  // cells per (m/s)
  int ui(int i, int j, int k) const { return i + (nx + 1) * (j + ny * k); }
  int vi(int i, int j, int k) const { return i + nx * (j + (ny + 1) * k); }
  int wi(int i, int j, int k) const { return i + nx * (j + ny * k); }
};

// How far the face (i, j, k) of component `axis` moves over the step, in cells: by its own
// component, and for each other one the mean of the four faces around it (clamped at the grid's
// edge, as the trilinear reads are).
template <int kAxis>
inline void face_displacement(const Faces& F, int i, int j, int k, float& dx, float& dy, float& dz) {
  if constexpr (kAxis == 0) {
    const int i0 = std::max(i - 1, 0), i1 = std::min(i, F.nx - 1);
    dx = F.own_step * F.u[F.ui(i, j, k)];
    dy = F.mean_step *
         ((F.v[F.vi(i0, j, k)] + F.v[F.vi(i1, j, k)]) + (F.v[F.vi(i0, j + 1, k)] + F.v[F.vi(i1, j + 1, k)]));
    dz = F.mean_step *
         ((F.w[F.wi(i0, j, k)] + F.w[F.wi(i1, j, k)]) + (F.w[F.wi(i0, j, k + 1)] + F.w[F.wi(i1, j, k + 1)]));
  } else if constexpr (kAxis == 1) {
    const int j0 = std::max(j - 1, 0), j1 = std::min(j, F.ny - 1);
    dx = F.mean_step *
         ((F.u[F.ui(i, j0, k)] + F.u[F.ui(i + 1, j0, k)]) + (F.u[F.ui(i, j1, k)] + F.u[F.ui(i + 1, j1, k)]));
    dy = F.own_step * F.v[F.vi(i, j, k)];
    dz = F.mean_step *
         ((F.w[F.wi(i, j0, k)] + F.w[F.wi(i, j1, k)]) + (F.w[F.wi(i, j0, k + 1)] + F.w[F.wi(i, j1, k + 1)]));
  } else {
    const int k0 = std::max(k - 1, 0), k1 = std::min(k, F.nz - 1);
    dx = F.mean_step *
         ((F.u[F.ui(i, j, k0)] + F.u[F.ui(i + 1, j, k0)]) + (F.u[F.ui(i, j, k1)] + F.u[F.ui(i + 1, j, k1)]));
    dy = F.mean_step *
         ((F.v[F.vi(i, j, k0)] + F.v[F.vi(i, j + 1, k0)]) + (F.v[F.vi(i, j, k1)] + F.v[F.vi(i, j + 1, k1)]));
    dz = F.own_step * F.w[F.wi(i, j, k)];
  }
}

// out[q] = value(i, j, k, p, q) for every value of a lattice, p its position in cell units,
// its rows shared out in fixed chunks.
template <typename Fn>
void for_each_value(const Lattice& from, int threads, std::vector<float>& out, Fn&& value) {
  const int rows = from.sy * from.sz;
  const int chunks = std::max(1, rows * from.sx / 4096);
  parallel_chunks_of(threads, static_cast<std::size_t>(rows), chunks, [&](std::size_t r0, std::size_t r1, int) {
    for (std::size_t r = r0; r < r1; ++r) {
      const int j = static_cast<int>(r) % from.sy, k = static_cast<int>(r) / from.sy;
      const float py = j + from.oy, pz = k + from.oz;
      for (int i = 0; i < from.sx; ++i) {
        const std::size_t q = r * from.sx + i;
        out[q] = value(i, j, k, i + from.ox, py, pz, q);
      }
    }
  });
}

// The face (i, j, k) of component kAxis carried over the step by its own velocity (Euler).
template <int kAxis>
[[gnu::always_inline]] inline void euler_face(const Faces& F, const Lattice& from, int i, int j, int k,
                                              float* row_out) {
  float dx, dy, dz;
  face_displacement<kAxis>(F, i, j, k, dx, dy, dz);
  const float px = i + from.ox, py = j + from.oy, pz = k + from.oz;
  row_out[i] = sample_fast(from, px - dx, py - dy, pz - dz);
}

#if KENKA_AVX2_KERNELS
// The same for a whole row, eight faces at a time in AVX2: the face velocities from plain loads;
// the eight corners of each trilinear read by plain loads and blends where every trace ends
// within a cell of its face (sample8_near, clamped at the grid's edges as the scalar path is),
// gathered where a trace goes further but stays inside (sample8), and by the scalar path
// otherwise; a row's last block is moved back to end with the row. Every lane does the scalar
// path's operations in its order (no fused multiply-add, no reassociation), so the values are
// the same to the bit. (Lambdas do not inherit a function's target, so there are none in here.)
__attribute__((target("avx2"))) inline __m256 lerp8(__m256 a, __m256 b, __m256 t) {
  return _mm256_add_ps(a, _mm256_mul_ps(t, _mm256_sub_ps(b, a)));
}
__attribute__((target("avx2"))) inline __m256 load8(const float* p) {
  return _mm256_loadu_ps(p);
}
__attribute__((target("avx2"))) inline __m256 sum4(const float* a, const float* b, const float* c, const float* d) {
  return _mm256_add_ps(_mm256_add_ps(load8(a), load8(b)), _mm256_add_ps(load8(c), load8(d)));
}

// sum4 for the first and the last block of a u row, whose faces 0 and nx take the v and w
// rows' first and last values twice (face_displacement's clamp), read without leaving the rows
// a and c (nx values each): for faces 0-7 the values (max(i - 1, 0), i) from a[0..7]; for faces
// nx-7..nx the values (i - 1, min(i, nx - 1)) from a[nx-8..nx-1], with a and c pointing there.
__attribute__((target("avx2"))) inline __m256 sum4_first(const float* a, const float* c) {
  const __m256i back = _mm256_setr_epi32(0, 0, 1, 2, 3, 4, 5, 6);
  const __m256 a1 = load8(a), c1 = load8(c);
  const __m256 a0 = _mm256_permutevar8x32_ps(a1, back), c0 = _mm256_permutevar8x32_ps(c1, back);
  return _mm256_add_ps(_mm256_add_ps(a0, a1), _mm256_add_ps(c0, c1));
}
__attribute__((target("avx2"))) inline __m256 sum4_last(const float* a, const float* c) {
  const __m256i on = _mm256_setr_epi32(1, 2, 3, 4, 5, 6, 7, 7);
  const __m256 a0 = load8(a), c0 = load8(c);
  const __m256 a1 = _mm256_permutevar8x32_ps(a0, on), c1 = _mm256_permutevar8x32_ps(c0, on);
  return _mm256_add_ps(_mm256_add_ps(a0, a1), _mm256_add_ps(c0, c1));
}

// Writes the eight faces from i0 traced back to cell-unit positions (qx, qy, qz), if all lie in
// sample_fast's interior; returns whether it did.
__attribute__((target("avx2"))) inline bool sample8(const Lattice& L, __m256 qx, __m256 qy, __m256 qz, float* out) {
  const __m256 gx = _mm256_sub_ps(qx, _mm256_set1_ps(L.ox));
  const __m256 gy = _mm256_sub_ps(qy, _mm256_set1_ps(L.oy));
  const __m256 gz = _mm256_sub_ps(qz, _mm256_set1_ps(L.oz));
  const __m256 zero = _mm256_setzero_ps();
  __m256 inside = _mm256_and_ps(_mm256_cmp_ps(gx, zero, _CMP_GE_OQ),
                                _mm256_cmp_ps(gx, _mm256_set1_ps(static_cast<float>(L.sx - 1)), _CMP_LT_OQ));
  inside = _mm256_and_ps(inside, _mm256_cmp_ps(gy, zero, _CMP_GE_OQ));
  inside = _mm256_and_ps(inside, _mm256_cmp_ps(gy, _mm256_set1_ps(static_cast<float>(L.sy - 1)), _CMP_LT_OQ));
  inside = _mm256_and_ps(inside, _mm256_cmp_ps(gz, zero, _CMP_GE_OQ));
  inside = _mm256_and_ps(inside, _mm256_cmp_ps(gz, _mm256_set1_ps(static_cast<float>(L.sz - 1)), _CMP_LT_OQ));
  if (_mm256_movemask_ps(inside) != 0xFF) return false;
  const __m256i ix = _mm256_cvttps_epi32(gx), iy = _mm256_cvttps_epi32(gy), iz = _mm256_cvttps_epi32(gz);
  const __m256 tx = _mm256_sub_ps(gx, _mm256_cvtepi32_ps(ix));
  const __m256 ty = _mm256_sub_ps(gy, _mm256_cvtepi32_ps(iy));
  const __m256 tz = _mm256_sub_ps(gz, _mm256_cvtepi32_ps(iz));
  const int sx = L.sx, sxy = L.sx * L.sy;
  const __m256i at = _mm256_add_epi32(ix, _mm256_add_epi32(_mm256_mullo_epi32(iy, _mm256_set1_epi32(sx)),
                                                           _mm256_mullo_epi32(iz, _mm256_set1_epi32(sxy))));
  const float* f = L.f;
  const __m256 a = _mm256_i32gather_ps(f, at, 4), b = _mm256_i32gather_ps(f + 1, at, 4);
  const __m256 c = _mm256_i32gather_ps(f + sx, at, 4), d = _mm256_i32gather_ps(f + sx + 1, at, 4);
  const __m256 e = _mm256_i32gather_ps(f + sxy, at, 4), ff = _mm256_i32gather_ps(f + sxy + 1, at, 4);
  const __m256 gg = _mm256_i32gather_ps(f + sxy + sx, at, 4), h = _mm256_i32gather_ps(f + sxy + sx + 1, at, 4);
  const __m256 c00 = lerp8(a, b, tx), c10 = lerp8(c, d, tx), c01 = lerp8(e, ff, tx), c11 = lerp8(gg, h, tx);
  const __m256 c0 = lerp8(c00, c10, ty), c1 = lerp8(c01, c11, ty);
  _mm256_storeu_ps(out, lerp8(c0, c1, tz));
  return true;
}

// Which corner each of eight lanes takes as its lower one along an axis: all the face's own
// (Here), all the one before (Back), or some of each (Mixed). Along x the v and w faces are
// always Here at the wind's Courant numbers, and u faces mostly all Back or all Here (the wind
// keeps its sign along a row), so most blocks read two values per row instead of three.
enum class Lanes { Here, Back, Mixed };

// The x-interpolation of one row of the lattice for eight faces whose trace moved less than a
// cell: each lane's two corners are (i-1, i) where `back` is set and (i, i+1) elsewhere, taken
// from plain loads (by blends where kX is Mixed) rather than gathered. At the row's ends the load
// that would leave the row is masked (lane 0 of the first block never looks back, lane 7 of the
// last always does: the clamp below sees to it, and so the first block is never all Back, the
// last never all Here).
struct NearRow {
  bool first, last;  // the block holds the row's first (last) value
};
template <Lanes kX>
__attribute__((target("avx2"))) inline __m256 near_x(const float* row, NearRow ends, __m256 back, __m256 tx) {
  if constexpr (kX == Lanes::Here) {
    return lerp8(load8(row), load8(row + 1), tx);
  } else if constexpr (kX == Lanes::Back) {
    return lerp8(load8(row - 1), load8(row), tx);
  } else {
    const __m256 a =
        ends.first ? _mm256_maskload_ps(row - 1, _mm256_setr_epi32(0, -1, -1, -1, -1, -1, -1, -1)) : load8(row - 1);
    const __m256 c =
        ends.last ? _mm256_maskload_ps(row + 1, _mm256_setr_epi32(-1, -1, -1, -1, -1, -1, -1, 0)) : load8(row + 1);
    const __m256 b = load8(row);
    return lerp8(_mm256_blendv_ps(b, a, back), _mm256_blendv_ps(c, b, back), tx);
  }
}
// The x- then y-interpolation in one plane: rows (j-1, j) where `back`, (j, j+1) elsewhere; `bits`
// is back's lane mask (0xFF all lanes back, 0 none), so a uniform block reads two rows, not three
// (and the grid's first and last rows, where the clamp makes it uniform, no row outside).
template <Lanes kX>
[[gnu::always_inline]] __attribute__((target("avx2"))) inline __m256 near_xy(const float* row, int sx, NearRow ends,
                                                                             __m256 xback, __m256 tx, __m256 back,
                                                                             int bits, __m256 ty) {
  if (bits == 0xFF) return lerp8(near_x<kX>(row - sx, ends, xback, tx), near_x<kX>(row, ends, xback, tx), ty);
  if (bits == 0) return lerp8(near_x<kX>(row, ends, xback, tx), near_x<kX>(row + sx, ends, xback, tx), ty);
  const __m256 lo = near_x<kX>(row - sx, ends, xback, tx), mid = near_x<kX>(row, ends, xback, tx);
  const __m256 hi = near_x<kX>(row + sx, ends, xback, tx);
  return lerp8(_mm256_blendv_ps(mid, lo, back), _mm256_blendv_ps(hi, mid, back), ty);
}

// One axis of sample<false>'s corner() for eight lanes: g clamped to [0, size - 1] as std::clamp
// does it (NaN passes through and fails the checks below), the lower corner's index capped at
// size - 2, and how far past it g lies. `own`: the faces' own index on the axis; `back`: the
// lanes whose lower corner is own - 1; returns the lanes whose lower corner is own - 1 or own.
// Without kClamp, for faces whose own index is 1 to size - 2: a lane that is near then lies
// inside [0, size - 1) already, where the clamp and the cap change nothing; a lane the clamp
// would have brought near (a trace leaving the lattice) is reported far instead, and is read by
// the slower paths, to the same value. (A negative g truncates to 0, not down: such lanes are
// not near either.)
struct NearAxis {
  __m256 t, back;
  __m256 near;
};
template <bool kClamp>
__attribute__((target("avx2"))) inline NearAxis near_axis(__m256 g, int size, __m256 own) {
  if constexpr (!kClamp) {
    // Here own - 1 >= 0, so the truncation of a near g is its floor: the lane is near where
    // own - 1 <= g < own + 1, back where g < own, and its lower corner own - 1 or own is the
    // integer the conversion would have found, the same float (NaN compares false: not near).
    const __m256 one = _mm256_set1_ps(1.0f);
    const __m256 back = _mm256_cmp_ps(g, own, _CMP_LT_OQ);
    const __m256 near = _mm256_and_ps(_mm256_cmp_ps(g, _mm256_sub_ps(own, one), _CMP_GE_OQ),
                                      _mm256_cmp_ps(g, _mm256_add_ps(own, one), _CMP_LT_OQ));
    return {_mm256_sub_ps(g, _mm256_sub_ps(own, _mm256_and_ps(back, one))), back, near};
  } else {
    const __m256 hi = _mm256_set1_ps(static_cast<float>(size - 1));
    g = _mm256_blendv_ps(g, hi, _mm256_cmp_ps(hi, g, _CMP_LT_OQ));
    g = _mm256_blendv_ps(g, _mm256_setzero_ps(), _mm256_cmp_ps(g, _mm256_setzero_ps(), _CMP_LT_OQ));
    const __m256 valid = _mm256_cmp_ps(g, g, _CMP_ORD_Q);
    const __m256i i = _mm256_min_epi32(_mm256_cvttps_epi32(g), _mm256_set1_epi32(size - 2));
    const __m256i d = _mm256_sub_epi32(i, _mm256_cvttps_epi32(own));
    const __m256i back = _mm256_cmpeq_epi32(d, _mm256_set1_epi32(-1));
    const __m256i here = _mm256_cmpeq_epi32(d, _mm256_setzero_si256());
    return {_mm256_sub_ps(g, _mm256_cvtepi32_ps(i)), _mm256_castsi256_ps(back),
            _mm256_and_ps(valid, _mm256_castsi256_ps(_mm256_or_si256(back, here)))};
  }
}

// The trilinear read of sample8_near once the lanes' corners are known, with x's lanes all kX.
template <Lanes kX>
[[gnu::always_inline]] __attribute__((target("avx2"))) inline __m256 near_block(const float* row, int sx, int sxy,
                                                                                NearRow ends, const NearAxis& x,
                                                                                const NearAxis& y, int ybits,
                                                                                const NearAxis& z, int zbits) {
  if (zbits == 0xFF) {
    return lerp8(near_xy<kX>(row - sxy, sx, ends, x.back, x.t, y.back, ybits, y.t),
                 near_xy<kX>(row, sx, ends, x.back, x.t, y.back, ybits, y.t), z.t);
  }
  if (zbits == 0) {
    return lerp8(near_xy<kX>(row, sx, ends, x.back, x.t, y.back, ybits, y.t),
                 near_xy<kX>(row + sxy, sx, ends, x.back, x.t, y.back, ybits, y.t), z.t);
  }
  const __m256 lo = near_xy<kX>(row - sxy, sx, ends, x.back, x.t, y.back, ybits, y.t);
  const __m256 mid = near_xy<kX>(row, sx, ends, x.back, x.t, y.back, ybits, y.t);
  const __m256 hi = near_xy<kX>(row + sxy, sx, ends, x.back, x.t, y.back, ybits, y.t);
  return lerp8(_mm256_blendv_ps(mid, lo, z.back), _mm256_blendv_ps(hi, mid, z.back), z.t);
}

// sample<false> (clamped to the lattice) for the eight faces (i0.., j, k) of the lattice when each
// lane's trace ends within a cell of its face (the wind's Courant numbers are about a tenth): the
// corners are then the face's own cell or its neighbour back along each axis, read from the 3 x 3
// rows around row (j, k) by plain loads. The same values as the scalar path (each lane
// interpolates the same eight numbers in the same order); returns false, writing nothing, where
// a trace went further. The lattice must be at least two values each way and the block inside
// its row. kClampX (kClampYZ): the block holds the row's first or last face (the row is the
// lattice's first or last along y or z); elsewhere the clamps are left out (near_axis).
template <bool kClampX, bool kClampYZ>
[[gnu::always_inline]] __attribute__((target("avx2"))) inline bool sample8_near(const Lattice& L, __m256 qx, __m256 qy,
                                                                                __m256 qz, int i0, int j, int k,
                                                                                float* out) {
  // The faces' own indices as floats (exact: a lattice is far smaller than 2^24).
  const __m256 lane = _mm256_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
  const NearAxis x = near_axis<kClampX>(_mm256_sub_ps(qx, _mm256_set1_ps(L.ox)), L.sx,
                                        _mm256_add_ps(_mm256_set1_ps(static_cast<float>(i0)), lane));
  const NearAxis y =
      near_axis<kClampYZ>(_mm256_sub_ps(qy, _mm256_set1_ps(L.oy)), L.sy, _mm256_set1_ps(static_cast<float>(j)));
  const NearAxis z =
      near_axis<kClampYZ>(_mm256_sub_ps(qz, _mm256_set1_ps(L.oz)), L.sz, _mm256_set1_ps(static_cast<float>(k)));
  if (_mm256_movemask_ps(_mm256_and_ps(x.near, _mm256_and_ps(y.near, z.near))) != 0xFF) return false;
  const int xbits = _mm256_movemask_ps(x.back);
  const int ybits = _mm256_movemask_ps(y.back), zbits = _mm256_movemask_ps(z.back);
  // The clamp keeps the first row's lanes from looking back and the last row's from looking on;
  // checked all the same, as a row outside the lattice must never be read.
  if constexpr (kClampYZ) {
    if ((j == 0 && ybits != 0) || (j == L.sy - 1 && ybits != 0xFF) || (k == 0 && zbits != 0) ||
        (k == L.sz - 1 && zbits != 0xFF)) {
      return false;
    }
  }
  const NearRow ends{i0 == 0, i0 + 8 == L.sx};
  const int sx = L.sx, sxy = L.sx * L.sy;
  const float* row = L.f + i0 + sx * j + sxy * k;
  __m256 result;
  if (xbits == 0 && !ends.last) {
    result = near_block<Lanes::Here>(row, sx, sxy, ends, x, y, ybits, z, zbits);
  } else if (xbits == 0xFF && !ends.first) {
    result = near_block<Lanes::Back>(row, sx, sxy, ends, x, y, ybits, z, zbits);
  } else {
    result = near_block<Lanes::Mixed>(row, sx, sxy, ends, x, y, ybits, z, zbits);
  }
  _mm256_storeu_ps(out, result);
  return true;
}

template <int kAxis>
__attribute__((target("avx2"))) void euler_row_avx2(const Faces& F, const Lattice& from, int j, int k, float* row_out) {
  // A component's own value and the other two's four-face sums to cells moved (Faces).
  const __m256 own_step = _mm256_set1_ps(F.own_step), mean_step = _mm256_set1_ps(F.mean_step);
  const __m256 step_x = kAxis == 0 ? own_step : mean_step, step_y = kAxis == 1 ? own_step : mean_step;
  const __m256 step_z = kAxis == 2 ? own_step : mean_step;
  const __m256 lane = _mm256_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
  const __m256 py = _mm256_set1_ps(j + from.oy), pz = _mm256_set1_ps(k + from.oz);
  // For u the face velocity's v and w reads are clamped at the row's two ends (face_displacement):
  // the first and last blocks take them from in-row loads with the end value repeated.
  const int end = from.sx;
  // The rows the face velocities are read from: the own component's, and the two rows of each
  // other component whose four faces around the face are averaged.
  const float* own = kAxis == 0 ? F.u + F.ui(0, j, k) : kAxis == 1 ? F.v + F.vi(0, j, k) : F.w + F.wi(0, j, k);
  const float *a0, *a1, *b0, *b1, *b2, *b3;
  if constexpr (kAxis == 0) {
    a0 = F.v + F.vi(0, j, k), a1 = F.v + F.vi(0, j + 1, k);
    b0 = F.w + F.wi(0, j, k), b1 = F.w + F.wi(0, j, k + 1), b2 = b3 = nullptr;
  } else if constexpr (kAxis == 1) {
    const int j0 = std::max(j - 1, 0), j1 = std::min(j, F.ny - 1);
    a0 = F.u + F.ui(0, j0, k), a1 = F.u + F.ui(0, j1, k);
    b0 = F.w + F.wi(0, j0, k), b1 = F.w + F.wi(0, j1, k), b2 = F.w + F.wi(0, j0, k + 1), b3 = F.w + F.wi(0, j1, k + 1);
  } else {
    const int k0 = std::max(k - 1, 0), k1 = std::min(k, F.nz - 1);
    a0 = F.u + F.ui(0, j, k0), a1 = F.u + F.ui(0, j, k1);
    b0 = F.v + F.vi(0, j, k0), b1 = F.v + F.vi(0, j + 1, k0), b2 = F.v + F.vi(0, j, k1), b3 = F.v + F.vi(0, j + 1, k1);
  }
  // The plain loads of the near path need two values each way across the row; the clamps are
  // needed only on the lattice's outer rows and at the ends of a row.
  const bool near = from.sy >= 2 && from.sz >= 2;
  const bool edge_row = j == 0 || j >= from.sy - 1 || k == 0 || k >= from.sz - 1;
  // (A u row of fewer than nine faces would have its first block be its last: then no block.)
  const bool blocks = kAxis == 0 ? end >= 9 : end >= 8;
  int i = 0;
  // Blocks of eight, the last one moved back to end at `end` where the faces do not split into
  // eights: its first faces are worked out twice, to the same values.
  for (; i < end && blocks; i = i + 8 < end ? std::min(i + 8, end - 8) : end) {
    __m256 vx, vy, vz;
    if constexpr (kAxis == 0) {
      vx = load8(own + i);
      if (i == 0) {
        vy = sum4_first(a0, a1);
        vz = sum4_first(b0, b1);
      } else if (i + 8 == end) {
        vy = sum4_last(a0 + i - 1, a1 + i - 1);
        vz = sum4_last(b0 + i - 1, b1 + i - 1);
      } else {
        vy = sum4(a0 + i - 1, a0 + i, a1 + i - 1, a1 + i);
        vz = sum4(b0 + i - 1, b0 + i, b1 + i - 1, b1 + i);
      }
    } else if constexpr (kAxis == 1) {
      vx = sum4(a0 + i, a0 + i + 1, a1 + i, a1 + i + 1);
      vy = load8(own + i);
      vz = sum4(b0 + i, b1 + i, b2 + i, b3 + i);
    } else {
      vx = sum4(a0 + i, a0 + i + 1, a1 + i, a1 + i + 1);
      vy = sum4(b0 + i, b1 + i, b2 + i, b3 + i);
      vz = load8(own + i);
    }
    const __m256 px =
        _mm256_add_ps(_mm256_add_ps(_mm256_set1_ps(static_cast<float>(i)), lane), _mm256_set1_ps(from.ox));
    const __m256 qx = _mm256_sub_ps(px, _mm256_mul_ps(step_x, vx)), qy = _mm256_sub_ps(py, _mm256_mul_ps(step_y, vy));
    const __m256 qz = _mm256_sub_ps(pz, _mm256_mul_ps(step_z, vz));
    const bool edge_x = i == 0 || i + 8 > from.sx - 1;
    bool done = false;
    if (near) {
      if (edge_row) {
        done = edge_x ? sample8_near<true, true>(from, qx, qy, qz, i, j, k, row_out + i)
                      : sample8_near<false, true>(from, qx, qy, qz, i, j, k, row_out + i);
      } else {
        done = edge_x ? sample8_near<true, false>(from, qx, qy, qz, i, j, k, row_out + i)
                      : sample8_near<false, false>(from, qx, qy, qz, i, j, k, row_out + i);
      }
    }
    if (!done && !sample8(from, qx, qy, qz, row_out + i)) {
      for (int q = i; q < i + 8; ++q) euler_face<kAxis>(F, from, q, j, k, row_out);
    }
  }
  for (; i < from.sx; ++i) euler_face<kAxis>(F, from, i, j, k, row_out);
}
#endif

// out = the component kAxis of `from`, carried over dt by the faces' own velocities (Euler), a
// row at a time; `wide`: by the AVX2 rows (the same values).
template <int kAxis>
void advect_component_euler(const Faces& F, const Lattice& from, int threads, bool wide, std::vector<float>& out) {
  const int rows = from.sy * from.sz;
  const int chunks = std::max(1, rows * from.sx / 4096);
  parallel_chunks_of(threads, static_cast<std::size_t>(rows), chunks, [&](std::size_t r0, std::size_t r1, int) {
    for (std::size_t r = r0; r < r1; ++r) {
      const int j = static_cast<int>(r) % from.sy, k = static_cast<int>(r) / from.sy;
      float* row_out = out.data() + r * from.sx;
#if KENKA_AVX2_KERNELS
      if (wide) {
        euler_row_avx2<kAxis>(F, from, j, k, row_out);
        continue;
      }
#endif
      for (int i = 0; i < from.sx; ++i) euler_face<kAxis>(F, from, i, j, k, row_out);
    }
  });
}

// out = the component `axis` of `from`, carried by `vel` over dt (dt < 0 traces forward) with a
// midpoint trace. With lo/hi, also the range of the values each result was interpolated from.
void advect_component(const Velocity& vel, const Lattice& from, float dt, int threads, std::vector<float>& out,
                      std::vector<float>* lo, std::vector<float>* hi) {
  for_each_value(from, threads, out, [&](int, int, int, float px, float py, float pz, std::size_t q) {
    float vx, vy, vz;
    vel.at(px, py, pz, vx, vy, vz);
    vel.at(px - 0.5f * dt * vx, py - 0.5f * dt * vy, pz - 0.5f * dt * vz, vx, vy, vz);
    const float qx = px - dt * vx, qy = py - dt * vy, qz = pz - dt * vz;
    if (lo) return sample<true>(from, qx, qy, qz, &(*lo)[q], &(*hi)[q]);
    return sample<false>(from, qx, qy, qz);
  });
}

}  // namespace

// The advection's buffers, kept by the workspace from step to step.
struct WindAdvectionWork {
  WindGridState old, fwd, back;
  std::vector<float> lo, hi;
  Velocity vel;
};
void free_scratch(WindAdvectionWork* p) {
  delete p;
}

void advect_wind(const WindGridModel& g, WindGridState& s, double dt, const WindSolverSettings& settings,
                 WindWorkspace& workspace) {
  const int threads = settings.threads;
  const bool maccormack = settings.advection == WindSolverSettings::Advection::MacCormack;
  const bool midpoint = settings.trace == WindSolverSettings::Trace::Midpoint;
  const bool wide = settings.wide_kernels && kenka::wide_kernels_available();
  WindAdvectionWork& work = workspace.advection.get();
  WindGridState &old = work.old, &fwd = work.fwd, &back = work.back;
  std::vector<float>&lo = work.lo, &hi = work.hi;
  Velocity& vel = work.vel;
  // The old velocities only (the pressure is not advected), swapped out rather than copied:
  // every face of the new ones is written below.
  old.u.swap(s.u);
  old.v.swap(s.v);
  old.w.swap(s.w);
  s.u.resize(old.u.size());
  s.v.resize(old.v.size());
  s.w.resize(old.w.size());
  const float step = static_cast<float>(dt);
  std::vector<float>* field[3] = {&s.u, &s.v, &s.w};
  if (!maccormack && !midpoint) {
    const float own_step = static_cast<float>(dt / g.dx_m);
    const Faces F{old.u.data(), old.v.data(), old.w.data(), g.nx, g.ny, g.nz, own_step, 0.25f * own_step};
    advect_component_euler<0>(F, lattice(g, old, 0), threads, wide, s.u);
    advect_component_euler<1>(F, lattice(g, old, 1), threads, wide, s.v);
    advect_component_euler<2>(F, lattice(g, old, 2), threads, wide, s.w);
    return;
  }
  vel.fill(g, old, threads);
  if (!maccormack) {
    for (int axis = 0; axis < 3; ++axis) {
      advect_component(vel, lattice(g, old, axis), step, threads, *field[axis], nullptr, nullptr);
    }
    return;
  }
  fwd = old;
  back = old;
  std::vector<float>* fwd_field[3] = {&fwd.u, &fwd.v, &fwd.w};
  std::vector<float>* back_field[3] = {&back.u, &back.v, &back.w};
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<float>& out = *field[axis];
    lo.resize(out.size());
    hi.resize(out.size());
    advect_component(vel, lattice(g, old, axis), step, threads, *fwd_field[axis], &lo, &hi);
    advect_component(vel, lattice(g, fwd, axis), -step, threads, *back_field[axis], nullptr, nullptr);
    const std::vector<float>& f = *fwd_field[axis];
    const std::vector<float>& b = *back_field[axis];
    const std::vector<float>* old_field[3] = {&old.u, &old.v, &old.w};
    const std::vector<float>& u0 = *old_field[axis];
    for (std::size_t q = 0; q < out.size(); ++q) out[q] = std::clamp(f[q] + 0.5f * (u0[q] - b[q]), lo[q], hi[q]);
  }
}

}  // namespace kenka::detail
