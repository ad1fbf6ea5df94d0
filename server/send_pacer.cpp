#include "server/send_pacer.hpp"

#include <algorithm>

namespace kenka::server {

SendPacer::SendPacer(double tick_s, std::size_t window, double most)
    : tick_s_(tick_s), most_(most), ring_(std::max<std::size_t>(window, 60), 0.0) {}

void SendPacer::add(double busy_s) {
  ring_[next_] = busy_s;
  next_ = (next_ + 1) % ring_.size();
  filled_ = std::min(filled_ + 1, ring_.size());
  if (++since_ < 60 || filled_ < 60) return;
  since_ = 0;
  std::vector<double> v(ring_.begin(), ring_.begin() + static_cast<std::ptrdiff_t>(filled_));
  const std::size_t k = static_cast<std::size_t>(0.99 * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  phase_s_ = std::clamp(v[k], 0.0, most_ * tick_s_);
}

}  // namespace kenka::server
