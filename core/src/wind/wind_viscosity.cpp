// Viscous diffusion, implicit (Stam 1999): (I - nu dt Laplacian) u_new = u for each velocity
// component on its own faces, so any viscosity and step are stable. Solved by conjugate
// gradients with the diagonal as preconditioner (the system is diagonally dominant, a few tens
// of iterations). Boundaries for the tangential velocity: at walls and solid cells no slip
// (the wall's velocity, through a ghost value 2 u_wall - u) or free slip (no flux); at the open
// sides and the open top a zero gradient. Faces whose normal velocity is prescribed are not
// solved and enter as known values.
#include <algorithm>
#include <array>
#include <cmath>

#include "wind/wind_grid_detail.hpp"

namespace kenka::detail {

namespace {

struct Lattice {
  int sx, sy, sz;
  int index(int i, int j, int k) const { return i + sx * (j + sy * k); }
};

bool fixed_face(const WindGridModel& g, const InflowFaces& in, int axis, int i, int j, int k) {
  return axis == 0 ? u_fixed(g, in, i, j, k) : axis == 1 ? v_fixed(g, in, i, j, k) : w_fixed(g, i, j, k);
}

// Whether a side of the grid is a wall, for the tangential velocity along it. side: 0 x_lo,
// 1 x_hi, 2 y_lo, 3 y_hi, 4 ground, 5 top.
bool wall_side(const WindGridModel& g, const InflowFaces& in, int side) {
  if (g.boundaries.kind == WindBoundaries::Kind::Box) return true;
  const SideFace f[4] = {in.x_lo, in.x_hi, in.y_lo, in.y_hi};
  if (side < 4) return f[side] == SideFace::Wall;
  return side == 4;  // the ground; the top is open
}

}  // namespace

int diffuse_wind(const WindGridModel& g, const WindInflow& inflow, WindGridState& s, double dt) {
  if (!(g.viscosity_m2_s > 0.0)) return 0;
  const InflowFaces in = inflow_faces(g, inflow);
  const double lambda = g.viscosity_m2_s * dt / (g.dx_m * g.dx_m);
  const bool box = g.boundaries.kind == WindBoundaries::Kind::Box;
  std::vector<float>* field[3] = {&s.u, &s.v, &s.w};
  int total_iterations = 0;
  static constexpr int d[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  for (int axis = 0; axis < 3; ++axis) {
    const Lattice lat{g.nx + (axis == 0), g.ny + (axis == 1), g.nz + (axis == 2)};
    std::vector<float>& u = *field[axis];
    // Unknowns and their couplings.
    std::vector<int> unknown(u.size(), -1), face;
    for (int k = 0; k < lat.sz; ++k) {
      for (int j = 0; j < lat.sy; ++j) {
        for (int i = 0; i < lat.sx; ++i) {
          if (fixed_face(g, in, axis, i, j, k)) continue;
          unknown[lat.index(i, j, k)] = static_cast<int>(face.size());
          face.push_back(lat.index(i, j, k));
        }
      }
    }
    const std::size_t n = face.size();
    if (n == 0) continue;
    std::vector<std::array<int, 6>> nb(n);
    std::vector<double> diag(n, 1.0), b(n);
    for (std::size_t m = 0; m < n; ++m) {
      const int f = face[m];
      const int i = f % lat.sx, j = (f / lat.sx) % lat.sy, k = f / (lat.sx * lat.sy);
      b[m] = u[f];
      const int idx[3] = {i, j, k};
      const int size[3] = {lat.sx, lat.sy, lat.sz};
      for (int e = 0; e < 6; ++e) {
        nb[m][e] = -1;
        const int dir = e / 2;
        const int a = i + d[e][0], bb = j + d[e][1], c = k + d[e][2];
        const int q = idx[dir] + d[e][dir];
        if (dir == axis) {
          // Along the component: the next face of the same component.
          if (q < 0 || q >= size[dir]) continue;  // past an open side: zero gradient
          const int nf = lat.index(a, bb, c);
          diag[m] += lambda;
          if (unknown[nf] >= 0) {
            nb[m][e] = unknown[nf];
          } else {
            b[m] += lambda * u[nf];  // a prescribed face: known value
          }
          continue;
        }
        // Across the component: a wall or solid there is tangential to it.
        bool wall = false, outside = q < 0 || q >= size[dir];
        if (outside) {
          wall = wall_side(g, in, e);
        } else {
          // The neighbouring face touches the cells on both sides of it along `axis`.
          int lo[3] = {a, bb, c}, hi[3] = {a, bb, c};
          lo[axis] -= 1;
          wall = g.is_solid(lo[0], lo[1], lo[2]) || g.is_solid(hi[0], hi[1], hi[2]);
        }
        // A grid one cell thick across `dir` is a 2-D flow: the faces that bound it there slide.
        const int cells_across[3] = {g.nx, g.ny, g.nz};
        if (outside && cells_across[dir] == 1) wall = false;
        if (wall) {
          if (!g.boundaries.no_slip) continue;  // free slip: no flux through the wall
          double u_wall = 0.0;
          if (box && outside && e == 5) u_wall = g.boundaries.lid_velocity_m_s[axis];
          diag[m] += 2.0 * lambda;
          b[m] += 2.0 * lambda * u_wall;
          continue;
        }
        if (outside) continue;  // open side or top: zero gradient
        const int nf = lat.index(a, bb, c);
        diag[m] += lambda;
        if (unknown[nf] >= 0) {
          nb[m][e] = unknown[nf];
        } else {
          b[m] += lambda * u[nf];
        }
      }
    }
    // Conjugate gradients, Jacobi-preconditioned, from the current velocity.
    std::vector<double> x(n), r(n), z(n), p(n), q(n);
    for (std::size_t m = 0; m < n; ++m) x[m] = u[face[m]];
    auto apply = [&](const std::vector<double>& v, std::vector<double>& out) {
      for (std::size_t m = 0; m < n; ++m) {
        double sum = diag[m] * v[m];
        for (int e : nb[m]) {
          if (e >= 0) sum -= lambda * v[e];
        }
        out[m] = sum;
      }
    };
    apply(x, q);
    double rz = 0.0, bnorm = 0.0;
    for (std::size_t m = 0; m < n; ++m) {
      r[m] = b[m] - q[m];
      z[m] = r[m] / diag[m];
      p[m] = z[m];
      rz += r[m] * z[m];
      bnorm = std::max(bnorm, std::abs(b[m]));
    }
    const double stop = 1e-7 * std::max(bnorm, 1e-6);
    for (int it = 0; it < 500; ++it) {
      double worst = 0.0;
      for (double e : r) worst = std::max(worst, std::abs(e));
      if (worst <= stop) break;
      ++total_iterations;
      apply(p, q);
      double pq = 0.0;
      for (std::size_t m = 0; m < n; ++m) pq += p[m] * q[m];
      const double alpha = rz / pq;
      double rz_new = 0.0;
      for (std::size_t m = 0; m < n; ++m) {
        x[m] += alpha * p[m];
        r[m] -= alpha * q[m];
        z[m] = r[m] / diag[m];
        rz_new += r[m] * z[m];
      }
      const double beta = rz_new / rz;
      rz = rz_new;
      for (std::size_t m = 0; m < n; ++m) p[m] = z[m] + beta * p[m];
    }
    for (std::size_t m = 0; m < n; ++m) u[face[m]] = static_cast<float>(x[m]);
  }
  return total_iterations;
}

void apply_canopy_drag(const WindGridModel& g, WindGridState& s, double dt) {
  if (g.canopy_drag_per_m.empty()) return;
  // du/dt = -Cd a |U| u, taken implicitly in u with |U| from the start of the step, so that a
  // dense canopy slows the wind toward rest and never reverses it.
  const WindGridState old = s;
  const Vec3 o = g.origin_m;
  static const Vec3 kOffset[3] = {Vec3(0.0, 0.5, 0.5), Vec3(0.5, 0.0, 0.5), Vec3(0.5, 0.5, 0.0)};
  std::vector<float>* field[3] = {&s.u, &s.v, &s.w};
  auto drag_at = [&](int i, int j, int k) -> double {
    if (i < 0 || j < 0 || k < 0 || i >= g.nx || j >= g.ny || k >= g.nz) return 0.0;
    return g.canopy_drag_per_m[g.cell(i, j, k)];
  };
  for_each_face(g, 1, [&](int axis, int i, int j, int k, std::size_t q) {
    int a = i, b = j, c = k;
    (axis == 0 ? a : axis == 1 ? b : c) -= 1;
    const double cd_a = 0.5 * (drag_at(i, j, k) + drag_at(a, b, c));
    if (cd_a <= 0.0) return;
    const double speed = sample_wind(g, old, o + g.dx_m * (Vec3(i, j, k) + kOffset[axis])).norm();
    (*field[axis])[q] = static_cast<float>((*field[axis])[q] / (1.0 + dt * cd_a * speed));
  });
}

}  // namespace kenka::detail
