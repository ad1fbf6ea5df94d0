// Wind boundaries: the log-law inflow on the side faces the wind enters by, walls where it runs
// along a face (within 5 deg), open outflow on the others and on the top, the ground closed
// (free slip), no flow through solid cells. A box (WindBoundaries::Kind::Box) is walls all round.
#include <cmath>
#include <cstdint>
#include <vector>

#include "wind/wind_grid_detail.hpp"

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

// Which faces the boundaries set, listed once per grid, inflow sides (they change only when the
// wind turns across a side) and seed of gusts: the side faces the inflow feeds, with the place
// parts of the gusts' waves there (GustWaves::Place), and those held at rest.
struct BoundaryFaces {
  int nx = -1, ny = -1, nz = -1;
  double dx_m = 0.0;
  Vec3 origin_m = Vec3::Zero();
  std::vector<std::uint8_t> solid;  // the grid's solid cells the lists are of
  InflowFaces sides;
  WindBoundaries::Kind kind = WindBoundaries::Kind::OpenAir;
  std::uint64_t gust_seed = 0;
  std::vector<int> u_in, v_in, u_rest, v_rest, w_rest;
  std::vector<GustWaves::Place> u_place, v_place;  // per u_in and v_in face
};

// The lists above and the values worked out from them, kept by the workspace.
struct WindBoundaryCache {
  BoundaryFaces faces;
  WindBoundaryValues values;
  std::vector<Vec3> profile;  // a value per layer of cells
};
void free_scratch(WindBoundaryCache* p) {
  delete p;
}

namespace {

bool same_sides(const InflowFaces& a, const InflowFaces& b) {
  return a.x_lo == b.x_lo && a.x_hi == b.x_hi && a.y_lo == b.y_lo && a.y_hi == b.y_hi;
}

const BoundaryFaces& boundary_faces(const WindGridModel& g, const InflowFaces& in, const WindInflow& inflow,
                                    const GustWaves& waves, BoundaryFaces& b) {
  if (b.nx == g.nx && b.ny == g.ny && b.nz == g.nz && b.dx_m == g.dx_m && b.origin_m == g.origin_m &&
      b.solid == g.solid && same_sides(b.sides, in) && b.kind == g.boundaries.kind && b.gust_seed == inflow.gust_seed) {
    return b;
  }
  b = BoundaryFaces{};
  b.nx = g.nx;
  b.ny = g.ny;
  b.nz = g.nz;
  b.dx_m = g.dx_m;
  b.origin_m = g.origin_m;
  b.solid = g.solid;
  b.sides = in;
  b.kind = g.boundaries.kind;
  b.gust_seed = inflow.gust_seed;
  for (int k = 0; k < g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i <= g.nx; ++i) {
        if (!u_fixed(g, in, i, j, k)) continue;
        const bool stop = g.is_solid(i - 1, j, k) || g.is_solid(i, j, k) || is_wall(g, in, 'x', i);
        (stop ? b.u_rest : b.u_in).push_back(u_index(g, i, j, k));
      }
    }
    for (int j = 0; j <= g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        if (!v_fixed(g, in, i, j, k)) continue;
        const bool stop = g.is_solid(i, j - 1, k) || g.is_solid(i, j, k) || is_wall(g, in, 'y', j);
        (stop ? b.v_rest : b.v_in).push_back(v_index(g, i, j, k));
      }
    }
  }
  for (int k = 0; k <= g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        if (w_fixed(g, i, j, k)) b.w_rest.push_back(w_index(g, i, j, k));
      }
    }
  }
  for (const int q : b.u_in) {
    const int j = q / (g.nx + 1) % g.ny, k = q / ((g.nx + 1) * g.ny);
    b.u_place.push_back(waves.at_place(g.origin_m.y() + (j + 0.5) * g.dx_m, g.origin_m.z() + (k + 0.5) * g.dx_m));
  }
  for (const int q : b.v_in) {
    const int i = q % g.nx, k = q / (g.nx * (g.ny + 1));
    b.v_place.push_back(waves.at_place(g.origin_m.x() + (i + 0.5) * g.dx_m, g.origin_m.z() + (k + 0.5) * g.dx_m));
  }
  return b;
}

}  // namespace

const WindBoundaryValues& wind_boundary_values(const WindGridModel& g, const WindInflow& inflow, double time_s,
                                               WindWorkspace& workspace) {
  WindBoundaryCache& cache = workspace.boundary.get();
  const InflowFaces in = inflow_faces(g, inflow);
  const GustWaves waves(inflow);
  const BoundaryFaces& b = boundary_faces(g, in, inflow, waves, cache.faces);
  WindBoundaryValues& values = cache.values;
  values.u_in = &b.u_in;
  values.v_in = &b.v_in;
  values.u_rest = &b.u_rest;
  values.v_rest = &b.v_rest;
  values.w_rest = &b.w_rest;
  const bool gusty = inflow.gustiness > 0.0;
  std::vector<Vec3>& profile = cache.profile;
  profile.resize(g.nz);
  for (int k = 0; k < g.nz; ++k) profile[k] = inflow_velocity(inflow, g.origin_m.z() + (k + 0.5) * g.dx_m);
  const GustWaves::Time now = waves.at_time(time_s);
  values.u_value.resize(b.u_in.size());
  values.v_value.resize(b.v_in.size());
  for (std::size_t f = 0; f < b.u_in.size(); ++f) {
    const int k = b.u_in[f] / ((g.nx + 1) * g.ny);
    const double gust = gusty ? waves.factor(now, b.u_place[f]) : 1.0;
    values.u_value[f] = static_cast<float>(gust * profile[k].x());
  }
  for (std::size_t f = 0; f < b.v_in.size(); ++f) {
    const int k = b.v_in[f] / (g.nx * (g.ny + 1));
    const double gust = gusty ? waves.factor(now, b.v_place[f]) : 1.0;
    values.v_value[f] = static_cast<float>(gust * profile[k].y());
  }
  return values;
}

void apply_wind_boundaries(const WindBoundaryValues& values, WindGridState& s) {
  for (std::size_t f = 0; f < values.u_in->size(); ++f) s.u[(*values.u_in)[f]] = values.u_value[f];
  for (std::size_t f = 0; f < values.v_in->size(); ++f) s.v[(*values.v_in)[f]] = values.v_value[f];
  for (int q : *values.u_rest) s.u[q] = 0.0f;
  for (int q : *values.v_rest) s.v[q] = 0.0f;
  for (int q : *values.w_rest) s.w[q] = 0.0f;
}

void apply_wind_boundaries(const WindGridModel& g, const WindInflow& inflow, WindGridState& s,
                           WindWorkspace& workspace) {
  apply_wind_boundaries(wind_boundary_values(g, inflow, s.time_s, workspace), s);
}

}  // namespace kenka::detail
