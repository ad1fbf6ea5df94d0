#include "client/tick_clock.hpp"

#include <algorithm>
#include <cmath>

namespace kenka::client {

void TickClock::add(Clock::time_point arrival, std::uint32_t sent_us, std::uint64_t tick) {
  const double before_s = 1e-6 * sent_us + period_s_ * static_cast<double>(tick == 0 ? 0 : tick - 1);
  zero_.push_back(arrival - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(before_s)));
  while (zero_.size() > kWindow) zero_.pop_front();
}

TickClock::Clock::time_point TickClock::zero() const {
  return *std::min_element(zero_.begin(), zero_.end());
}

std::uint64_t TickClock::next_tick(Clock::time_point now) const {
  if (zero_.empty()) return 0;
  const double since_s = std::chrono::duration<double>(now - zero()).count();
  return since_s < 0.0 ? 0 : static_cast<std::uint64_t>(std::floor(since_s / period_s_)) + 1;
}

TickClock::Clock::time_point TickClock::due(Clock::time_point now, double lead_s) const {
  if (zero_.empty()) return now;
  const Clock::time_point at =
      zero() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s_ * next_tick(now)));
  return at - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(lead_s));
}

void TickClock::note_input(bool in_time, Clock::time_point now) {
  if (!window_open_) {
    window_open_ = true;
    window_began_ = now;
  }
  if (!in_time) {
    ++late_;
    ++window_misses_;
  }
  if (now - window_began_ < std::chrono::duration<double>(kLeadWindow_s)) return;
  if (window_misses_ == 0) {
    extra_s_ = std::max(0.0, extra_s_ - 0.5 * kLeadStep_s);
  } else {
    extra_s_ = std::min(extra_s_ + kLeadStep_s * (window_misses_ / kMissesPerStep), period_s_);
  }
  window_misses_ = 0;
  window_began_ = now;
}

}  // namespace kenka::client
