// Semi-Lagrangian advection (Stam, "Stable Fluids", SIGGRAPH 1999): each face velocity takes
// the value found where the flow came from, traced back over dt with a midpoint (RK2) step and
// read by trilinear interpolation; unconditionally stable at any time step.
#include "parallel_chunks.hpp"
#include "wind_grid_detail.hpp"

namespace kenka::detail {

void advect_wind(const WindGridModel& g, WindGridState& s, double dt, int threads) {
  const WindGridState old = s;
  auto back = [&](const Vec3& x) {
    const Vec3 v1 = sample_wind(g, old, x);
    const Vec3 v2 = sample_wind(g, old, x - 0.5 * dt * v1);
    return Vec3(x - dt * v2);
  };
  const double h = g.dx_m;
  const Vec3& o = g.origin_m;
  // Each face is computed from `old` alone, so faces can be shared out in any way.
  const std::size_t nu = s.u.size(), nv = s.v.size();
  parallel_chunks(threads, nu + nv + s.w.size(), [&](std::size_t b, std::size_t e, int) {
    for (std::size_t f = b; f < e; ++f) {
      if (f < nu) {
        const int i = static_cast<int>(f % (g.nx + 1)), j = static_cast<int>(f / (g.nx + 1) % g.ny);
        const int k = static_cast<int>(f / (static_cast<std::size_t>(g.nx + 1) * g.ny));
        s.u[f] = static_cast<float>(sample_wind_component(g, old, 0, back(o + h * Vec3(i, j + 0.5, k + 0.5))));
      } else if (f < nu + nv) {
        const std::size_t q = f - nu;
        const int i = static_cast<int>(q % g.nx), j = static_cast<int>(q / g.nx % (g.ny + 1));
        const int k = static_cast<int>(q / (static_cast<std::size_t>(g.nx) * (g.ny + 1)));
        s.v[q] = static_cast<float>(sample_wind_component(g, old, 1, back(o + h * Vec3(i + 0.5, j, k + 0.5))));
      } else {
        const std::size_t q = f - nu - nv;
        const int i = static_cast<int>(q % g.nx), j = static_cast<int>(q / g.nx % g.ny);
        const int k = static_cast<int>(q / (static_cast<std::size_t>(g.nx) * g.ny));
        s.w[q] = static_cast<float>(sample_wind_component(g, old, 2, back(o + h * Vec3(i + 0.5, j + 0.5, k))));
      }
    }
  });
}

}  // namespace kenka::detail
