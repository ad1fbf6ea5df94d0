#include "client/line_end_model.hpp"

#include <algorithm>

namespace kenka::client {

// The line's stiffness at the stylus in series with the coupling.
double LineEndModel::shown_stiffness(double line_stiffness_n_m) const {
  const double k = feel_.force_scale * feel_.world_per_device * std::max(0.0, line_stiffness_n_m);
  const double kc = feel_.coupling_stiffness_n_m;
  return k + kc > 0.0 ? k * kc / (k + kc) : 0.0;
}

double LineEndModel::displayed_stiffness_n_m() const {
  return shown_stiffness(feed_.stiffness_n_m);
}

Vec3 LineEndModel::model_force(const LineFeed& f, const Vec3& stylus_m) const {
  const double pulled_out_m = -f.direction.dot(stylus_m - f.stylus_ref_m);
  // A line pulls and never pushes.
  const double t = std::max(0.0, feel_.force_scale * f.tension_n + shown_stiffness(f.stiffness_n_m) * pulled_out_m);
  return t * f.direction;
}

void LineEndModel::refresh(const LineFeed& feed, double now_s, const Vec3& stylus_m) {
  LineFeed f = feed;
  const double n = f.direction.norm();
  f.direction = n > 1e-9 ? Vec3(f.direction / n) : Vec3(Vec3::UnitZ());
  const Vec3 was = has_ ? force(stylus_m, now_s) : Vec3::Zero();
  feed_ = f;
  jump_ = has_ ? Vec3(model_force(feed_, stylus_m) - was) : Vec3::Zero();
  since_s_ = now_s;
  has_ = true;
}

Vec3 LineEndModel::force(const Vec3& stylus_m, double now_s) const {
  if (!has_) return Vec3::Zero();
  const double left = feel_.blend_s > 0.0 ? std::clamp(1.0 - (now_s - since_s_) / feel_.blend_s, 0.0, 1.0) : 0.0;
  return model_force(feed_, stylus_m) - left * jump_;
}

}  // namespace kenka::client
