#include <algorithm>

#include "stages.hpp"

namespace kenka::detail {

Vec3 wind_at(const Model& model, const WindGridState& wind, const Vec3& p) {
  if (model.wind.has_grid) return sample_wind(model.wind.grid, wind, p);
  return model.wind.velocity_m_s;
}

void wind_at_batch(const Model& model, const WindGridState& wind, const std::vector<Vec3>& points,
                   std::vector<Vec3>& out) {
  if (model.wind.has_grid) {
    sample_wind_batch(model.wind.grid, wind, points, out);
  } else {
    out.assign(points.size(), model.wind.velocity_m_s);
  }
}

void advance_wind(const Model& model, State& state) {
  const WindModel& w = model.wind;
  if (!w.has_grid || state.tick % static_cast<std::uint64_t>(std::max(1, w.ticks_per_step)) != 0) return;
  WindSolverSettings settings = w.solver;
  settings.measure_divergence = false;  // nobody reads it here
  wind_step(w.grid, state.wind, inflow_at(w.inflow, w.schedule, state.wind.time_s),
            model.dt_s * std::max(1, w.ticks_per_step), settings);
}

}  // namespace kenka::detail
