// Private layout helpers of the wind grid: face indexing and which faces are held fixed.
#pragma once

#include <cstdint>

#include "kenka/wind_grid.hpp"
#include "platform/parallel_chunks.hpp"

namespace kenka::detail {

inline int u_index(const WindGridModel& g, int i, int j, int k) {
  return i + (g.nx + 1) * (j + g.ny * k);
}
inline int v_index(const WindGridModel& g, int i, int j, int k) {
  return i + g.nx * (j + (g.ny + 1) * k);
}
inline int w_index(const WindGridModel& g, int i, int j, int k) {
  return i + g.nx * (j + g.ny * k);
}

// Calls fn(axis, i, j, k, q) for every face: axis 0 u, 1 v, 2 w; q its index in that array.
// Shared out over `threads` in fixed chunks (parallel_chunks.hpp): fn must touch only its face.
template <typename Fn>
void for_each_face(const WindGridModel& g, int threads, Fn&& fn) {
  const std::size_t nu = static_cast<std::size_t>(g.nx + 1) * g.ny * g.nz;
  const std::size_t nv = static_cast<std::size_t>(g.nx) * (g.ny + 1) * g.nz;
  const std::size_t nw = static_cast<std::size_t>(g.nx) * g.ny * (g.nz + 1);
  parallel_chunks(threads, nu + nv + nw, [&](std::size_t b, std::size_t e, int) {
    for (std::size_t f = b; f < e; ++f) {
      int axis = 0, sx = g.nx + 1, sy = g.ny;
      std::size_t q = f;
      if (f >= nu + nv) {
        axis = 2, sx = g.nx, sy = g.ny, q = f - nu - nv;
      } else if (f >= nu) {
        axis = 1, sx = g.nx, sy = g.ny + 1, q = f - nu;
      }
      const int i = static_cast<int>(q % sx), j = static_cast<int>(q / sx % sy);
      const int k = static_cast<int>(q / (static_cast<std::size_t>(sx) * sy));
      fn(axis, i, j, k, q);
    }
  });
}

// What each side face is. In: the wind enters, its normal velocity is the inflow profile's.
// Wall: the wind runs along it (within 5 deg), no flow through it, so that an old wind does
// not coast on after the wind turns. Open (outflow): pressure zero outside, the velocity
// follows from the projection.
enum class SideFace : std::uint8_t { In, Wall, Open };
struct InflowFaces {
  SideFace x_lo = SideFace::Open, x_hi = SideFace::Open, y_lo = SideFace::Open, y_hi = SideFace::Open;
};
InflowFaces inflow_faces(const WindGridModel& g, const WindInflow& inflow);

// A face whose normal velocity is prescribed (solid next to it, ground, lid, inflow).
bool u_fixed(const WindGridModel& g, const InflowFaces& in, int i, int j, int k);
bool v_fixed(const WindGridModel& g, const InflowFaces& in, int i, int j, int k);
bool w_fixed(const WindGridModel& g, int i, int j, int k);

// One component (0 u, 1 v, 2 w) of sample_wind.
double sample_wind_component(const WindGridModel& g, const WindGridState& s, int axis, const Vec3& p);

// The gusts' seeded waves (gust_factor), drawn once for many faces rather than once a face. A
// wave's phase is a part of time plus a part of place, and sin(a + b) = sin a cos b + cos a sin b:
// so a step takes a sine and a cosine per wave, and a face, whose place part never changes, a
// product per wave (a sine per wave and face had been a tenth of a wind step).
class GustWaves {
 public:
  static constexpr int kWaves = 8;
  struct Time {
    double sin_a[kWaves], cos_a[kWaves];
  };
  struct Place {
    double sin_b[kWaves], cos_b[kWaves];
  };
  explicit GustWaves(const WindInflow& inflow);
  Time at_time(double t_s) const;
  Place at_place(double across_m, double height_m) const;
  double factor(const Time& time, const Place& place) const;
  double factor(double t_s, double across_m, double height_m) const {
    return factor(at_time(t_s), at_place(across_m, height_m));
  }

 private:
  double amplitude_ = 0.0;
  double period_s_[kWaves], wavelength_m_[kWaves], phase_[kWaves];
};

// The prescribed normal velocities of the fixed faces at the wind's time `time_s`: worked out
// once and put on twice in a step (before the advection, and after the canopy and the
// viscosity, before the projection). The lists of faces are kept by the workspace for its
// grid (see wind_boundary.cpp), so a value is valid until the next call with that workspace.
struct WindBoundaryValues {
  const std::vector<int>*u_in = nullptr, *v_in = nullptr, *u_rest = nullptr, *v_rest = nullptr, *w_rest = nullptr;
  std::vector<float> u_value, v_value;  // per u_in and v_in face
};
const WindBoundaryValues& wind_boundary_values(const WindGridModel& g, const WindInflow& inflow, double time_s,
                                               WindWorkspace& workspace);
void apply_wind_boundaries(const WindBoundaryValues& values, WindGridState& s);
// The two at once, at s.time_s.
void apply_wind_boundaries(const WindGridModel& g, const WindInflow& inflow, WindGridState& s,
                           WindWorkspace& workspace);

// Semi-Lagrangian advection of all face velocities by themselves over dt: an Euler trace with
// the faces' own velocities, or a midpoint trace through cell-centred ones (which MacCormack,
// if asked, always uses).
void advect_wind(const WindGridModel& g, WindGridState& s, double dt_s, const WindSolverSettings& settings,
                 WindWorkspace& workspace);

// Implicit viscous diffusion (nothing without a viscosity); returns the iterations used.
int diffuse_wind(const WindGridModel& g, const WindInflow& inflow, WindGridState& s, double dt_s);
// Porous drag of the canopy cells (trees).
void apply_canopy_drag(const WindGridModel& g, WindGridState& s, double dt_s);

// Makes the field divergence-free; returns the iterations used.
int project_wind(const WindGridModel& g, const WindInflow& inflow, WindGridState& s, const WindSolverSettings& settings,
                 WindWorkspace& workspace);

}  // namespace kenka::detail
