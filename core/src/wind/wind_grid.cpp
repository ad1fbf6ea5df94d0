#include "kenka/wind_grid.hpp"

#include <algorithm>
#include <cmath>

#include "kenka/rng.hpp"
#include "platform/parallel_chunks.hpp"
#include "platform/wide_kernels.hpp"
#include "wind/wind_grid_detail.hpp"

namespace kenka {

bool WindGridModel::is_solid(int i, int j, int k) const {
  if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return false;
  return solid[cell(i, j, k)] != 0;
}

WindGridModel make_wind_grid(int nx, int ny, int nz, double dx_m, const Vec3& origin_m) {
  WindGridModel g;
  g.nx = nx;
  g.ny = ny;
  g.nz = nz;
  g.dx_m = dx_m;
  g.origin_m = origin_m;
  g.solid.assign(static_cast<std::size_t>(nx) * ny * nz, 0);
  return g;
}

void add_canopy_box(WindGridModel& g, const Vec3& lo, const Vec3& hi, double drag_per_m) {
  if (g.canopy_drag_per_m.empty()) g.canopy_drag_per_m.assign(g.solid.size(), 0.0f);
  for (int k = 0; k < g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        const Vec3 c = g.origin_m + g.dx_m * Vec3(i + 0.5, j + 0.5, k + 0.5);
        if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) {
          g.canopy_drag_per_m[g.cell(i, j, k)] += static_cast<float>(drag_per_m);
        }
      }
    }
  }
}

void add_solid_box(WindGridModel& g, const Vec3& lo, const Vec3& hi) {
  for (int k = 0; k < g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        const Vec3 c = g.origin_m + g.dx_m * Vec3(i + 0.5, j + 0.5, k + 0.5);
        if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) g.solid[g.cell(i, j, k)] = 1;
      }
    }
  }
}

double log_law_speed(const WindInflow& in, double z) {
  // u(z) = (u*/kappa) ln(z/z0): ratios of logarithms fix u*/kappa. Below z0 there is no wind.
  const double z0 = in.roughness_m;
  if (z <= z0) return 0.0;
  const double zb = in.blending_height_m;
  const double at_blend =
      in.speed_m_s * std::log(zb / kOpenCountryRoughness_m) / std::log(in.reference_height_m / kOpenCountryRoughness_m);
  return at_blend * std::log(z / z0) / std::log(zb / z0);
}

namespace detail {

GustWaves::GustWaves(const WindInflow& in) {
  // Eight waves with seeded periods (4 to 60 s), lateral wavelengths (60 to 400 m) and phases;
  // each has amplitude sqrt(2/8) sigma so that the sum's variance over time is sigma^2. Near the
  // ground the waves are slowed with the wind (a rough frozen-turbulence picture).
  Rng rng(in.gust_seed);
  amplitude_ = std::sqrt(2.0 / kWaves) * in.gustiness;
  for (int m = 0; m < kWaves; ++m) {
    period_s_[m] = rng.uniform(4.0, 60.0);
    wavelength_m_[m] = rng.uniform(60.0, 400.0);
    phase_[m] = rng.uniform(0.0, 2.0 * kPi);
  }
}

// Wave m: amplitude sin(2 pi (t / period + across / wavelength) + phase + 0.02 z), the time's
// part a = 2 pi t / period + phase, the place's b = 2 pi across / wavelength + 0.02 z (gusts
// arrive a little later aloft than below).
GustWaves::Time GustWaves::at_time(double t) const {
  Time out;
  for (int m = 0; m < kWaves; ++m) {
    const double a = 2.0 * kPi * t / period_s_[m] + phase_[m];
    out.sin_a[m] = std::sin(a);
    out.cos_a[m] = std::cos(a);
  }
  return out;
}

GustWaves::Place GustWaves::at_place(double across, double z) const {
  Place out;
  for (int m = 0; m < kWaves; ++m) {
    const double b = 2.0 * kPi * across / wavelength_m_[m] + 0.02 * z;
    out.sin_b[m] = std::sin(b);
    out.cos_b[m] = std::cos(b);
  }
  return out;
}

double GustWaves::factor(const Time& time, const Place& place) const {
  double sum = 0.0;
  for (int m = 0; m < kWaves; ++m) {
    sum += amplitude_ * (time.sin_a[m] * place.cos_b[m] + time.cos_a[m] * place.sin_b[m]);
  }
  return std::max(0.0, 1.0 + sum);
}

}  // namespace detail

double gust_factor(const WindInflow& in, double t, double across, double z) {
  return detail::GustWaves(in).factor(t, across, z);
}

WindInflow inflow_at(const WindInflow& base, const std::vector<WindChange>& schedule, double t) {
  WindInflow in = base;
  for (const auto& c : schedule) {
    if (t <= c.time_s) break;
    const double f = c.ramp_s > 0.0 ? std::min(1.0, (t - c.time_s) / c.ramp_s) : 1.0;
    double turn = std::fmod(c.direction_deg - in.direction_deg, 360.0);
    if (turn > 180.0) turn -= 360.0;
    if (turn < -180.0) turn += 360.0;
    in.direction_deg += f * turn;
    in.speed_m_s += f * (c.speed_m_s - in.speed_m_s);
  }
  return in;
}

Vec3 inflow_velocity(const WindInflow& in, double z) {
  const double a = in.direction_deg / kDegPerRad;
  return log_law_speed(in, z) * Vec3(std::cos(a), std::sin(a), 0.0);
}

WindGridState make_wind_state(const WindGridModel& g, const WindInflow& inflow) {
  WindGridState s;
  s.u.assign(static_cast<std::size_t>(g.nx + 1) * g.ny * g.nz, 0.0f);
  s.v.assign(static_cast<std::size_t>(g.nx) * (g.ny + 1) * g.nz, 0.0f);
  s.w.assign(static_cast<std::size_t>(g.nx) * g.ny * (g.nz + 1), 0.0f);
  s.pressure.assign(static_cast<std::size_t>(g.nx) * g.ny * g.nz, 0.0f);
  for (int k = 0; k < g.nz; ++k) {
    const double z = g.origin_m.z() + (k + 0.5) * g.dx_m;
    const Vec3 vel = inflow_velocity(inflow, z);
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i <= g.nx; ++i) s.u[detail::u_index(g, i, j, k)] = static_cast<float>(vel.x());
    }
    for (int j = 0; j <= g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) s.v[detail::v_index(g, i, j, k)] = static_cast<float>(vel.y());
    }
  }
  WindWorkspace workspace;  // once: the caches are not worth keeping
  detail::apply_wind_boundaries(g, inflow, s, workspace);
  detail::project_wind(g, inflow, s, WindSolverSettings{}, workspace);
  return s;
}

namespace {

// Trilinear interpolation of a staggered component, at continuous index (gx, gy, gz) of its
// own lattice of size (sx, sy, sz), clamped to it.
double trilinear(const std::vector<float>& f, int sx, int sy, int sz, double gx, double gy, double gz) {
  gx = clamp_coordinate(gx, 0.0, static_cast<double>(sx - 1));
  gy = clamp_coordinate(gy, 0.0, static_cast<double>(sy - 1));
  gz = clamp_coordinate(gz, 0.0, static_cast<double>(sz - 1));
  const int i = std::min(static_cast<int>(gx), std::max(sx - 2, 0));
  const int j = std::min(static_cast<int>(gy), std::max(sy - 2, 0));
  const int k = std::min(static_cast<int>(gz), std::max(sz - 2, 0));
  const double tx = sx > 1 ? gx - i : 0.0, ty = sy > 1 ? gy - j : 0.0, tz = sz > 1 ? gz - k : 0.0;
  const int i1 = std::min(i + 1, sx - 1), j1 = std::min(j + 1, sy - 1), k1 = std::min(k + 1, sz - 1);
  auto at = [&](int a, int b, int c) { return static_cast<double>(f[a + sx * (b + sy * c)]); };
  const double c00 = at(i, j, k) + tx * (at(i1, j, k) - at(i, j, k));
  const double c10 = at(i, j1, k) + tx * (at(i1, j1, k) - at(i, j1, k));
  const double c01 = at(i, j, k1) + tx * (at(i1, j, k1) - at(i, j, k1));
  const double c11 = at(i, j1, k1) + tx * (at(i1, j1, k1) - at(i, j1, k1));
  const double c0 = c00 + ty * (c10 - c00), c1 = c01 + ty * (c11 - c01);
  return c0 + tz * (c1 - c0);
}

}  // namespace

namespace detail {
double sample_wind_component(const WindGridModel& g, const WindGridState& s, int axis, const Vec3& p) {
  const Vec3 q = (p - g.origin_m) / g.dx_m;
  if (axis == 0) return trilinear(s.u, g.nx + 1, g.ny, g.nz, q.x(), q.y() - 0.5, q.z() - 0.5);
  if (axis == 1) return trilinear(s.v, g.nx, g.ny + 1, g.nz, q.x() - 0.5, q.y(), q.z() - 0.5);
  return trilinear(s.w, g.nx, g.ny, g.nz + 1, q.x() - 0.5, q.y() - 0.5, q.z());
}
}  // namespace detail

Vec3 sample_wind(const WindGridModel& g, const WindGridState& s, const Vec3& p) {
  const Vec3 q = (p - g.origin_m) / g.dx_m;
  return Vec3(trilinear(s.u, g.nx + 1, g.ny, g.nz, q.x(), q.y() - 0.5, q.z() - 0.5),
              trilinear(s.v, g.nx, g.ny + 1, g.nz, q.x() - 0.5, q.y(), q.z() - 0.5),
              trilinear(s.w, g.nx, g.ny, g.nz + 1, q.x() - 0.5, q.y() - 0.5, q.z()));
}

namespace {

#if KENKA_AVX2_KERNELS
// trilinear()'s clamp, corner read and interpolation for four lanes.
__attribute__((target("avx2"))) inline __m256d clamp4(__m256d v, int size) {
  const __m256d hi = _mm256_set1_pd(static_cast<double>(size - 1)), zero = _mm256_setzero_pd();
  v = _mm256_blendv_pd(v, hi, _mm256_cmp_pd(hi, v, _CMP_LT_OQ));         // std::clamp: hi < v ? hi
  return _mm256_blendv_pd(v, zero, _mm256_cmp_pd(v, zero, _CMP_LT_OQ));  // v < lo ? lo first
}
__attribute__((target("avx2"))) inline __m256d lerp4(__m256d a, __m256d b, __m256d t) {
  return _mm256_add_pd(a, _mm256_mul_pd(t, _mm256_sub_pd(b, a)));
}

// Lanes 0-3 of lo and hi: f[at[l] + offset] and the float after it (unaligned 8-byte loads:
// the pairs start at any float).
__attribute__((target("avx2"))) inline void row_pairs4(const float* f, const int* at, int offset, __m256d& lo,
                                                       __m256d& hi) {
  const __m128 p01 =
      _mm_castsi128_ps(_mm_unpacklo_epi64(_mm_loadu_si64(f + at[0] + offset), _mm_loadu_si64(f + at[1] + offset)));
  const __m128 p23 =
      _mm_castsi128_ps(_mm_unpacklo_epi64(_mm_loadu_si64(f + at[2] + offset), _mm_loadu_si64(f + at[3] + offset)));
  lo = _mm256_cvtps_pd(_mm_shuffle_ps(p01, p23, _MM_SHUFFLE(2, 0, 2, 0)));
  hi = _mm256_cvtps_pd(_mm_shuffle_ps(p01, p23, _MM_SHUFFLE(3, 1, 3, 1)));
}
// trilinear() for four points at once (wide_kernels.hpp: each lane does its operations in its
// order, so the same values): the clamp, the corner indices and the weights in lanes. The lattice
// having two values each way, a lane's upper corner along x is its lower one's neighbour in the
// row (i1 = i + 1, and so on), so each of its four rows is one 8-byte load, shuffled into lanes:
// a third faster than gathering the eight corners a float a lane (808 points of the standard
// match's lines, 33 -> 21 ns a point). (gx, gy, gz) must not be NaN. Inlined into sample_wind4,
// so that what two components' reads share (v's and w's x, shifted half a cell, on lattices of
// the same width; u's and w's y; u's and v's z) is clamped and split once: a fifth fewer
// instructions for the points' sampling.
[[gnu::always_inline]] __attribute__((target("avx2"))) inline __m256d trilinear4(const float* f, int sx, int sy, int sz,
                                                                                 __m256d gx, __m256d gy, __m256d gz) {
  gx = clamp4(gx, sx);
  gy = clamp4(gy, sy);
  gz = clamp4(gz, sz);
  const __m128i i = _mm_min_epi32(_mm256_cvttpd_epi32(gx), _mm_set1_epi32(sx - 2));
  const __m128i j = _mm_min_epi32(_mm256_cvttpd_epi32(gy), _mm_set1_epi32(sy - 2));
  const __m128i k = _mm_min_epi32(_mm256_cvttpd_epi32(gz), _mm_set1_epi32(sz - 2));
  const __m256d tx = _mm256_sub_pd(gx, _mm256_cvtepi32_pd(i)), ty = _mm256_sub_pd(gy, _mm256_cvtepi32_pd(j));
  const __m256d tz = _mm256_sub_pd(gz, _mm256_cvtepi32_pd(k));
  const __m128i vsx = _mm_set1_epi32(sx), vsy = _mm_set1_epi32(sy);
  alignas(16) int at[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(at),
                  _mm_add_epi32(i, _mm_mullo_epi32(vsx, _mm_add_epi32(j, _mm_mullo_epi32(vsy, k)))));
  const int sxy = sx * sy;
  __m256d a, b;
  row_pairs4(f, at, 0, a, b);
  const __m256d c00 = lerp4(a, b, tx);
  row_pairs4(f, at, sx, a, b);
  const __m256d c10 = lerp4(a, b, tx);
  row_pairs4(f, at, sxy, a, b);
  const __m256d c01 = lerp4(a, b, tx);
  row_pairs4(f, at, sxy + sx, a, b);
  const __m256d c11 = lerp4(a, b, tx);
  return lerp4(lerp4(c00, c10, ty), lerp4(c01, c11, ty), tz);
}

// sample_wind for points [b, e), four at a time where no coordinate is NaN; returns where it
// stopped (the rest for the plain path).
__attribute__((target("avx2"))) std::size_t sample_wind4(const WindGridModel& g, const WindGridState& s,
                                                         const Vec3* points, Vec3* out, std::size_t b, std::size_t e) {
  if (g.nx < 2 || g.ny < 2 || g.nz < 2) return b;
  const __m256d ox = _mm256_set1_pd(g.origin_m.x()), oy = _mm256_set1_pd(g.origin_m.y());
  const __m256d oz = _mm256_set1_pd(g.origin_m.z()), dx = _mm256_set1_pd(g.dx_m), half = _mm256_set1_pd(0.5);
  for (; b + 4 <= e; b += 4) {
    const Vec3* p = points + b;
    const __m256d px = _mm256_setr_pd(p[0].x(), p[1].x(), p[2].x(), p[3].x());
    const __m256d py = _mm256_setr_pd(p[0].y(), p[1].y(), p[2].y(), p[3].y());
    const __m256d pz = _mm256_setr_pd(p[0].z(), p[1].z(), p[2].z(), p[3].z());
    const __m256d ordered = _mm256_and_pd(_mm256_cmp_pd(px, py, _CMP_ORD_Q), _mm256_cmp_pd(pz, pz, _CMP_ORD_Q));
    if (_mm256_movemask_pd(ordered) != 0xF) break;
    const __m256d qx = _mm256_div_pd(_mm256_sub_pd(px, ox), dx), qy = _mm256_div_pd(_mm256_sub_pd(py, oy), dx);
    const __m256d qz = _mm256_div_pd(_mm256_sub_pd(pz, oz), dx);
    const __m256d qx5 = _mm256_sub_pd(qx, half), qy5 = _mm256_sub_pd(qy, half), qz5 = _mm256_sub_pd(qz, half);
    double u[4], v[4], w[4];
    _mm256_storeu_pd(u, trilinear4(s.u.data(), g.nx + 1, g.ny, g.nz, qx, qy5, qz5));
    _mm256_storeu_pd(v, trilinear4(s.v.data(), g.nx, g.ny + 1, g.nz, qx5, qy, qz5));
    _mm256_storeu_pd(w, trilinear4(s.w.data(), g.nx, g.ny, g.nz + 1, qx5, qy5, qz));
    for (int l = 0; l < 4; ++l) out[b + l] = Vec3(u[l], v[l], w[l]);
  }
  return b;
}
#endif

}  // namespace

void sample_wind_batch(const WindGridModel& g, const WindGridState& s, const std::vector<Vec3>& points,
                       std::vector<Vec3>& out, int threads) {
  out.resize(points.size());
  const bool wide = wide_kernels_available();
  detail::parallel_chunks(threads, points.size(), [&](std::size_t b, std::size_t e, int) {
#if KENKA_AVX2_KERNELS
    if (wide) {
      const std::size_t first = b;
      b = sample_wind4(g, s, points.data(), out.data(), b, e);
      // The last one to three points as a block of four ending with them, the points before
      // them worked out again to the same values: a line's 101 nodes had left one to the plain
      // path, and a tail's up to three, about an eighth of the chains' sampling time.
      if (b < e && e - b < 4 && e - first >= 4) {
        const std::size_t last = e - 4;
        if (sample_wind4(g, s, points.data(), out.data(), last, e) == e) b = e;
      }
    }
#endif
    for (std::size_t i = b; i < e; ++i) out[i] = sample_wind(g, s, points[i]);
  });
}

double reference_speed(const WindGridModel& g, const WindInflow& inflow) {
  return std::max({inflow.speed_m_s, g.boundaries.lid_velocity_m_s.norm(), 0.1});
}

void measure_divergence(const WindGridModel& g, const WindGridState& s, double u_ref, double& max_out, double& rms_out,
                        int threads) {
  // Per chunk of rows, combined in chunk order: the same figures whatever the thread count.
  const int rows = g.ny * g.nz;
  const int chunks = std::max(1, rows * g.nx / 4096);
  std::vector<double> mx(chunks, 0.0), sum2(chunks, 0.0);
  std::vector<long> count(chunks, 0);
  detail::parallel_chunks_of(
      threads, static_cast<std::size_t>(rows), chunks, [&](std::size_t r0, std::size_t r1, int c) {
        double chunk_max = 0.0, chunk_sum2 = 0.0;  // locals: the partials' vectors share cache lines
        long chunk_count = 0;
        for (std::size_t r = r0; r < r1; ++r) {
          const int j = static_cast<int>(r) % g.ny, k = static_cast<int>(r) / g.ny;
          for (int i = 0; i < g.nx; ++i) {
            if (g.solid[g.cell(i, j, k)]) continue;
            const double div = s.u[detail::u_index(g, i + 1, j, k)] - s.u[detail::u_index(g, i, j, k)] +
                               s.v[detail::v_index(g, i, j + 1, k)] - s.v[detail::v_index(g, i, j, k)] +
                               s.w[detail::w_index(g, i, j, k + 1)] - s.w[detail::w_index(g, i, j, k)];
            // |div u| dx / U = |sum of face fluxes| / U (dx cancels)
            const double scaled = std::abs(div) / u_ref;
            chunk_max = std::max(chunk_max, scaled);
            chunk_sum2 += scaled * scaled;
            ++chunk_count;
          }
        }
        mx[c] = chunk_max;
        sum2[c] = chunk_sum2;
        count[c] = chunk_count;
      });
  long n = 0;
  for (long c : count) n += c;
  max_out = *std::max_element(mx.begin(), mx.end());
  rms_out = n > 0 ? std::sqrt(detail::ordered_sum(sum2) / n) : 0.0;
}

WindStepStats wind_step(const WindGridModel& g, WindGridState& s, const WindInflow& inflow, double dt_s,
                        const WindSolverSettings& settings) {
  WindWorkspace workspace;
  return wind_step(g, s, inflow, dt_s, settings, workspace);
}

WindStepStats wind_step(const WindGridModel& g, WindGridState& s, const WindInflow& inflow, double dt_s,
                        const WindSolverSettings& settings, WindWorkspace& workspace) {
  WindStepStats stats;
  // 1. the wind arriving now, on the upwind faces
  const detail::WindBoundaryValues& boundaries = detail::wind_boundary_values(g, inflow, s.time_s, workspace);
  detail::apply_wind_boundaries(boundaries, s);
  // 2. the wind carries itself along
  detail::advect_wind(g, s, dt_s, settings, workspace);
  // 3. trees slow it, viscosity spreads it
  detail::apply_canopy_drag(g, s, dt_s);
  detail::diffuse_wind(g, inflow, s, dt_s);
  detail::apply_wind_boundaries(boundaries, s);
  // 4. incompressible again
  stats.iterations = detail::project_wind(g, inflow, s, settings, workspace);
  s.time_s += dt_s;
  if (settings.measure_divergence) {
    measure_divergence(g, s, reference_speed(g, inflow), stats.max_divergence, stats.rms_divergence, settings.threads);
  }
  ++s.steps;
  return stats;
}

}  // namespace kenka
