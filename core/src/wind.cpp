#include "stages.hpp"

namespace kenka::detail {

Vec3 wind_at(const Model& model, const Vec3&) {
  return model.wind.velocity_m_s;
}

}  // namespace kenka::detail
