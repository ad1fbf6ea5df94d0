#include "kenka/haptics/force_safety.hpp"

#include <algorithm>
#include <cmath>

namespace kenka::haptics {

SafetySettings safety_for(double max_continuous_force_n) {
  SafetySettings s;
  s.clamp_n = max_continuous_force_n;
  s.rate_n_per_tick = max_continuous_force_n / 25.0;
  return s;
}

void ForceSafety::enable(double t_s) {
  enabled_ = true;
  enabled_at_s_ = t_s;
}

Vec3 ForceSafety::filter(const Vec3& wanted_n, double t_s, Hazard hazard) {
  ++counts_.ticks;
  Vec3 want = wanted_n;
  if (!want.allFinite() && hazard == Hazard::None) hazard = Hazard::NotFinite;
  switch (hazard) {
    case Hazard::None:
      break;
    case Hazard::Stale:
      ++counts_.stale;
      break;
    case Hazard::Cut:
      ++counts_.cut;
      break;
    case Hazard::NotFinite:
      ++counts_.not_finite;
      break;
  }
  if (hazard != Hazard::None || !enabled_) want.setZero();
  // The clamp, lowered from zero to full over the soft start.
  double clamp = set_.clamp_n;
  if (enabled_ && set_.soft_start_s > 0.0 && t_s - enabled_at_s_ < set_.soft_start_s) {
    clamp *= std::max(0.0, t_s - enabled_at_s_) / set_.soft_start_s;
  }
  const double n = want.norm();
  if (n > clamp) {
    if (n > set_.clamp_n)
      ++counts_.clamped;
    else
      ++counts_.soft_start;
    want *= clamp / n;
  }
  // The rate limit: the change in the vector, not only in its length.
  const Vec3 change = want - last_;
  const double c = change.norm();
  if (c > set_.rate_n_per_tick) {
    ++counts_.rate_limited;
    want = last_ + change * (set_.rate_n_per_tick / c);
  }
  last_ = want;
  counts_.max_force_n = std::max(counts_.max_force_n, want.norm());
  return want;
}

}  // namespace kenka::haptics
