// Semi-Lagrangian advection (Stam, "Stable Fluids", SIGGRAPH 1999): each face velocity takes
// the value found where the flow came from, traced back over dt with a midpoint (RK2) step and
// read by trilinear interpolation; unconditionally stable at any time step.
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
  static const Vec3 kOffset[3] = {Vec3(0.0, 0.5, 0.5), Vec3(0.5, 0.0, 0.5), Vec3(0.5, 0.5, 0.0)};
  std::vector<float>* field[3] = {&s.u, &s.v, &s.w};
  for_each_face(g, threads, [&](int axis, int i, int j, int k, std::size_t q) {
    const Vec3 x = o + h * (Vec3(i, j, k) + kOffset[axis]);
    (*field[axis])[q] = static_cast<float>(sample_wind_component(g, old, axis, back(x)));
  });
}

}  // namespace kenka::detail
