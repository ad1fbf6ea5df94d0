// Semi-Lagrangian advection (Stam, "Stable Fluids", SIGGRAPH 1999): each face velocity takes
// the value found where the flow came from, traced back over dt with a midpoint (RK2) step and
// read by trilinear interpolation; unconditionally stable at any time step. The MacCormack
// option (Selle, Fedkiw, Kim, Liu & Rossignac, J. Sci. Comput. 35, 2008) traces the result
// forward again, takes half the round trip's error off, and limits the corrected value to the
// eight values the first interpolation used, so it stays stable.
#include <algorithm>
#include <cmath>

#include "wind_grid_detail.hpp"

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
  const float g = std::clamp(p, 0.0f, static_cast<float>(size - 1));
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

// out = the component `axis` of `from`, carried by `vel` over dt (dt < 0 traces forward).
// With lo/hi, also the range of the values each result was interpolated from.
void advect_component(const WindGridModel& g, const Velocity& vel, const Lattice& from, float dt, int threads,
                      std::vector<float>& out, std::vector<float>* lo, std::vector<float>* hi) {
  const int rows = from.sy * from.sz;
  const int chunks = std::max(1, rows * from.sx / 4096);
  parallel_chunks_of(threads, static_cast<std::size_t>(rows), chunks, [&](std::size_t r0, std::size_t r1, int) {
    for (std::size_t r = r0; r < r1; ++r) {
      const int j = static_cast<int>(r) % from.sy, k = static_cast<int>(r) / from.sy;
      const float py = j + from.oy, pz = k + from.oz;
      float* o = out.data() + r * from.sx;
      for (int i = 0; i < from.sx; ++i) {
        const float px = i + from.ox;
        float vx, vy, vz;
        vel.at(px, py, pz, vx, vy, vz);
        vel.at(px - 0.5f * dt * vx, py - 0.5f * dt * vy, pz - 0.5f * dt * vz, vx, vy, vz);
        const float qx = px - dt * vx, qy = py - dt * vy, qz = pz - dt * vz;
        if (lo) {
          o[i] = sample<true>(from, qx, qy, qz, &(*lo)[r * from.sx + i], &(*hi)[r * from.sx + i]);
        } else {
          o[i] = sample<false>(from, qx, qy, qz);
        }
      }
    }
  });
  (void)g;
}

}  // namespace

void advect_wind(const WindGridModel& g, WindGridState& s, double dt, int threads, bool maccormack) {
  thread_local WindGridState old, fwd, back;
  thread_local std::vector<float> lo, hi;
  thread_local Velocity vel;
  old = s;
  vel.fill(g, old, threads);
  const float step = static_cast<float>(dt);
  std::vector<float>* field[3] = {&s.u, &s.v, &s.w};
  if (!maccormack) {
    for (int axis = 0; axis < 3; ++axis) {
      advect_component(g, vel, lattice(g, old, axis), step, threads, *field[axis], nullptr, nullptr);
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
    advect_component(g, vel, lattice(g, old, axis), step, threads, *fwd_field[axis], &lo, &hi);
    advect_component(g, vel, lattice(g, fwd, axis), -step, threads, *back_field[axis], nullptr, nullptr);
    const std::vector<float>& f = *fwd_field[axis];
    const std::vector<float>& b = *back_field[axis];
    const std::vector<float>* old_field[3] = {&old.u, &old.v, &old.w};
    const std::vector<float>& u0 = *old_field[axis];
    for (std::size_t q = 0; q < out.size(); ++q) out[q] = std::clamp(f[q] + 0.5f * (u0[q] - b[q]), lo[q], hi[q]);
  }
}

}  // namespace kenka::detail
