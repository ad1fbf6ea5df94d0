// Wind boundaries: the log-law inflow on the side faces the wind enters by, walls where it runs
// along a face (within 5 deg), open outflow on the others and on the top, the ground closed
// (free slip), no flow through solid cells. A box (WindBoundaries::Kind::Box) is walls all round.
#include <cmath>

#include "wind_grid_detail.hpp"

namespace kenka::detail {

InflowFaces inflow_faces(const WindGridModel& g, const WindInflow& inflow) {
  if (g.boundaries.kind == WindBoundaries::Kind::Box)
    return {SideFace::Wall, SideFace::Wall, SideFace::Wall, SideFace::Wall};
  const double a = inflow.direction_deg / kDegPerRad;
  const double cx = std::cos(a), cy = std::sin(a);
  const double along = std::sin(5.0 / kDegPerRad);
  // `into` is the wind's component into the grid through the face.
  auto kind = [&](double into) {
    return into > along ? SideFace::In : (into < -along ? SideFace::Open : SideFace::Wall);
  };
  return {kind(cx), kind(-cx), kind(cy), kind(-cy)};
}

bool u_fixed(const WindGridModel& g, const InflowFaces& in, int i, int j, int k) {
  if (g.is_solid(i - 1, j, k) || g.is_solid(i, j, k)) return true;
  return (i == 0 && in.x_lo != SideFace::Open) || (i == g.nx && in.x_hi != SideFace::Open);
}

bool v_fixed(const WindGridModel& g, const InflowFaces& in, int i, int j, int k) {
  if (g.is_solid(i, j - 1, k) || g.is_solid(i, j, k)) return true;
  return (j == 0 && in.y_lo != SideFace::Open) || (j == g.ny && in.y_hi != SideFace::Open);
}

namespace {
bool is_wall(const WindGridModel& g, const InflowFaces& in, char axis, int index) {
  if (axis == 'x') return (index == 0 && in.x_lo == SideFace::Wall) || (index == g.nx && in.x_hi == SideFace::Wall);
  return (index == 0 && in.y_lo == SideFace::Wall) || (index == g.ny && in.y_hi == SideFace::Wall);
}
}  // namespace

bool w_fixed(const WindGridModel& g, int i, int j, int k) {
  // The ground is closed; the top is open like the outflow faces: a lid would squeeze the wind
  // over a building and speed it up, as in a wind tunnel with too much blockage.
  if (k == 0) return true;
  if (k == g.nz) return g.boundaries.kind == WindBoundaries::Kind::Box;
  return g.is_solid(i, j, k - 1) || g.is_solid(i, j, k);
}

void apply_wind_boundaries(const WindGridModel& g, const WindInflow& inflow, WindGridState& s) {
  const InflowFaces in = inflow_faces(g, inflow);
  const bool gusty = inflow.gustiness > 0.0;
  for (int k = 0; k < g.nz; ++k) {
    const double z = g.origin_m.z() + (k + 0.5) * g.dx_m;
    const Vec3 vel = inflow_velocity(inflow, z);
    for (int j = 0; j < g.ny; ++j) {
      const double gust = gusty ? gust_factor(inflow, s.time_s, g.origin_m.y() + (j + 0.5) * g.dx_m, z) : 1.0;
      for (int i = 0; i <= g.nx; ++i) {
        if (!u_fixed(g, in, i, j, k)) continue;
        const bool stop = g.is_solid(i - 1, j, k) || g.is_solid(i, j, k) || is_wall(g, in, 'x', i);
        s.u[u_index(g, i, j, k)] = stop ? 0.0f : static_cast<float>(gust * vel.x());
      }
    }
    for (int j = 0; j <= g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        if (!v_fixed(g, in, i, j, k)) continue;
        const double gust = gusty ? gust_factor(inflow, s.time_s, g.origin_m.x() + (i + 0.5) * g.dx_m, z) : 1.0;
        const bool stop = g.is_solid(i, j - 1, k) || g.is_solid(i, j, k) || is_wall(g, in, 'y', j);
        s.v[v_index(g, i, j, k)] = stop ? 0.0f : static_cast<float>(gust * vel.y());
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
