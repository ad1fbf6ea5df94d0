#include "client/render/wind_streaks.hpp"

#include "kenka/wind_grid.hpp"

namespace kenka::render {

WindStreaks::WindStreaks(const Vec3& lo, const Vec3& hi, int count, std::uint64_t seed) : lo_(lo), hi_(hi), rng_(seed) {
  for (int i = 0; i < count; ++i) {
    p_.emplace_back(rng_.uniform(lo.x(), hi.x()), rng_.uniform(lo.y(), hi.y()), rng_.uniform(lo.z(), hi.z()));
    u_.push_back(Vec3::Zero());
  }
}

Vec3 WindStreaks::wind_at(const Model& model, const State& state, const Vec3& p) const {
  if (model.wind.has_grid && !state.wind.u.empty()) return sample_wind(model.wind.grid, state.wind, p);
  return model.wind.velocity_m_s;
}

void WindStreaks::advance(const Model& model, const State& state, double dt_s) {
  for (std::size_t i = 0; i < p_.size(); ++i) {
    u_[i] = wind_at(model, state, p_[i]);
    p_[i] += dt_s * u_[i];
    bool out = false;
    for (int a = 0; a < 3; ++a) out = out || p_[i][a] < lo_[a] || p_[i][a] > hi_[a];
    if (!out) continue;
    // Back in on the side the wind comes from: a random point, then stepped upwind to the box's face.
    Vec3 q(rng_.uniform(lo_.x(), hi_.x()), rng_.uniform(lo_.y(), hi_.y()), rng_.uniform(lo_.z(), hi_.z()));
    const Vec3 u = wind_at(model, state, q);
    const double speed = u.head<2>().norm();
    if (speed > 1e-6) {
      const Vec2 dir = u.head<2>() / speed;
      // The furthest upwind point of the box along -dir from q.
      double t = 1e30;
      for (int a = 0; a < 2; ++a) {
        if (dir[a] > 1e-9) t = std::min(t, (q[a] - lo_[a]) / dir[a]);
        if (dir[a] < -1e-9) t = std::min(t, (q[a] - hi_[a]) / dir[a]);
      }
      if (t < 1e29) q.head<2>() -= 0.999 * t * dir;
    }
    p_[i] = q;
    u_[i] = u;
  }
}

std::vector<std::pair<Vec3, Vec3>> WindStreaks::streaks(double trail_s) const {
  std::vector<std::pair<Vec3, Vec3>> out;
  out.reserve(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) out.emplace_back(p_[i] - trail_s * u_[i], p_[i]);
  return out;
}

}  // namespace kenka::render
