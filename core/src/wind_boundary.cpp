// Wind boundaries: the log-law inflow on the upwind side faces, open outflow on the others,
// the ground and the lid closed (free slip), no flow through solid cells.
#include <cmath>

#include "wind_grid_detail.hpp"

namespace kenka::detail {

InflowFaces inflow_faces(const WindInflow& inflow) {
  const double a = inflow.direction_deg / kDegPerRad;
  const double cx = std::cos(a), cy = std::sin(a);
  constexpr double kAlong = 1e-9;  // a face the wind only grazes is open
  return {cx > kAlong, cx < -kAlong, cy > kAlong, cy < -kAlong};
}

bool u_fixed(const WindGridModel& g, const InflowFaces& in, int i, int j, int k) {
  if (g.is_solid(i - 1, j, k) || g.is_solid(i, j, k)) return true;
  return (i == 0 && in.x_lo) || (i == g.nx && in.x_hi);
}

bool v_fixed(const WindGridModel& g, const InflowFaces& in, int i, int j, int k) {
  if (g.is_solid(i, j - 1, k) || g.is_solid(i, j, k)) return true;
  return (j == 0 && in.y_lo) || (j == g.ny && in.y_hi);
}

bool w_fixed(const WindGridModel& g, int i, int j, int k) {
  if (k == 0 || k == g.nz) return true;  // ground and lid
  return g.is_solid(i, j, k - 1) || g.is_solid(i, j, k);
}

void apply_wind_boundaries(const WindGridModel& g, const WindInflow& inflow, WindGridState& s) {
  const InflowFaces in = inflow_faces(inflow);
  for (int k = 0; k < g.nz; ++k) {
    const Vec3 vel = inflow_velocity(inflow, g.origin_m.z() + (k + 0.5) * g.dx_m);
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i <= g.nx; ++i) {
        if (!u_fixed(g, in, i, j, k)) continue;
        const bool solid = g.is_solid(i - 1, j, k) || g.is_solid(i, j, k);
        s.u[u_index(g, i, j, k)] = solid ? 0.0f : static_cast<float>(vel.x());
      }
    }
    for (int j = 0; j <= g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        if (!v_fixed(g, in, i, j, k)) continue;
        const bool solid = g.is_solid(i, j - 1, k) || g.is_solid(i, j, k);
        s.v[v_index(g, i, j, k)] = solid ? 0.0f : static_cast<float>(vel.y());
      }
    }
  }
  for (int k = 0; k <= g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        if (w_fixed(g, i, j, k)) s.w[w_index(g, i, j, k)] = 0.0f;
      }
    }
  }
}

}  // namespace kenka::detail
