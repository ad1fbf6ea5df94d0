// Private layout helpers of the wind grid: face indexing and which faces are held fixed.
#pragma once

#include "kenka/wind_grid.hpp"

namespace kenka::detail {

inline int u_index(const WindGridModel& g, int i, int j, int k) { return i + (g.nx + 1) * (j + g.ny * k); }
inline int v_index(const WindGridModel& g, int i, int j, int k) { return i + g.nx * (j + (g.ny + 1) * k); }
inline int w_index(const WindGridModel& g, int i, int j, int k) { return i + g.nx * (j + g.ny * k); }

// What each side face is. In: the wind enters, its normal velocity is the inflow profile's.
// Wall: the wind runs along it (within 5 deg), no flow through it, so that an old wind does
// not coast on after the wind turns. Open (outflow): pressure zero outside, the velocity
// follows from the projection.
enum class SideFace : std::uint8_t { In, Wall, Open };
struct InflowFaces {
  SideFace x_lo = SideFace::Open, x_hi = SideFace::Open, y_lo = SideFace::Open, y_hi = SideFace::Open;
};
InflowFaces inflow_faces(const WindInflow& inflow);

// A face whose normal velocity is prescribed (solid next to it, ground, lid, inflow).
bool u_fixed(const WindGridModel& g, const InflowFaces& in, int i, int j, int k);
bool v_fixed(const WindGridModel& g, const InflowFaces& in, int i, int j, int k);
bool w_fixed(const WindGridModel& g, int i, int j, int k);

// One component (0 u, 1 v, 2 w) of sample_wind.
double sample_wind_component(const WindGridModel& g, const WindGridState& s, int axis, const Vec3& p);

// Puts the prescribed normal velocities on the fixed faces.
void apply_wind_boundaries(const WindGridModel& g, const WindInflow& inflow, WindGridState& s);

// Semi-Lagrangian advection of all face velocities by themselves over dt.
void advect_wind(const WindGridModel& g, WindGridState& s, double dt_s, int threads);

// Makes the field divergence-free; returns the iterations used.
int project_wind(const WindGridModel& g, const WindInflow& inflow, WindGridState& s, const WindSolverSettings& settings);

}  // namespace kenka::detail
