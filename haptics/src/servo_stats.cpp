#include "kenka/haptics/servo_stats.hpp"

#include <algorithm>

namespace kenka::haptics {

void PeriodMeter::tick(double t_s) {
  if (ticks_ == 0) {
    first_s_ = last_s_ = t_s;
    ticks_ = 1;
    return;
  }
  const double p = t_s - last_s_;
  last_s_ = t_s;
  ++ticks_;
  max_s_ = std::max(max_s_, p);
  if (p > 1.5e-3) ++overruns_;
  const int bin = std::clamp(static_cast<int>(p / kBin_s), 0, kBins);
  ++bins_[bin];
}

ServoStats PeriodMeter::stats() const {
  ServoStats s;
  s.ticks = ticks_;
  if (ticks_ < 2) return s;
  s.seconds = last_s_ - first_s_;
  const std::uint64_t periods = ticks_ - 1;
  s.rate_hz = s.seconds > 0.0 ? periods / s.seconds : 0.0;
  s.period_mean_ms = 1e3 * s.seconds / periods;
  s.period_max_ms = 1e3 * max_s_;
  s.overruns = overruns_;
  // The p99: the upper edge of the bin where the count passes 99 %.
  const std::uint64_t want = periods - periods / 100;
  std::uint64_t seen = 0;
  for (int b = 0; b <= kBins; ++b) {
    seen += bins_[b];
    if (seen >= want) {
      s.period_p99_ms = std::min(1e3 * (b + 1) * kBin_s, s.period_max_ms);
      break;
    }
  }
  return s;
}

}  // namespace kenka::haptics
