// Semi-Lagrangian advection (Stam, "Stable Fluids", SIGGRAPH 1999): each face velocity takes
// the value found where the flow came from, traced back over dt with a midpoint (RK2) step and
// read by trilinear interpolation; unconditionally stable at any time step.
#include "wind_grid_detail.hpp"

namespace kenka::detail {

void advect_wind(const WindGridModel& g, WindGridState& s, double dt) {
  const WindGridState old = s;
  auto back = [&](const Vec3& x) {
    const Vec3 v1 = sample_wind(g, old, x);
    const Vec3 v2 = sample_wind(g, old, x - 0.5 * dt * v1);
    return Vec3(x - dt * v2);
  };
  const double h = g.dx_m;
  const Vec3& o = g.origin_m;
  for (int k = 0; k < g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i <= g.nx; ++i) {
        const Vec3 x = o + h * Vec3(i, j + 0.5, k + 0.5);
        s.u[u_index(g, i, j, k)] = static_cast<float>(sample_wind_component(g, old, 0, back(x)));
      }
    }
    for (int j = 0; j <= g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        const Vec3 x = o + h * Vec3(i + 0.5, j, k + 0.5);
        s.v[v_index(g, i, j, k)] = static_cast<float>(sample_wind_component(g, old, 1, back(x)));
      }
    }
  }
  for (int k = 0; k <= g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        const Vec3 x = o + h * Vec3(i + 0.5, j + 0.5, k);
        s.w[w_index(g, i, j, k)] = static_cast<float>(sample_wind_component(g, old, 2, back(x)));
      }
    }
  }
}

}  // namespace kenka::detail
