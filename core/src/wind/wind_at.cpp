#include "wind/wind_at.hpp"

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

}  // namespace kenka::detail
