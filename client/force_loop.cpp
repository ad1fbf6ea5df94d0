#include "client/force_loop.hpp"

#include <algorithm>
#include <cmath>

namespace kenka::client {

namespace {
constexpr std::size_t kSentRing = 512;            // 4 s of inputs at 120 Hz
constexpr std::size_t kLogRows = 10 * 60 * 1000;  // ten minutes at 1 kHz
}  // namespace

bool force_preset(const std::string& name, double& force_scale) {
  if (name == "child") {
    force_scale = 0.006;
  } else if (name == "adult") {
    force_scale = 0.012;
  } else if (name == "strong") {
    force_scale = 0.018;
  } else {
    return false;
  }
  return true;
}

double coupling_stiffness_for(const haptics::DeviceLimits& l) {
  const double servo_period_s = 1e-3;
  const double colgate = l.damping_n_s_m > 0.0 ? 2.0 * l.damping_n_s_m / servo_period_s : l.max_stiffness_n_m;
  const double k = 0.5 * std::min(colgate, l.max_stiffness_n_m > 0.0 ? l.max_stiffness_n_m : colgate);
  return std::max(k, 0.0);
}

ForceLoop::ForceLoop(ForceLoopSettings s) : set_(s), model_(s.feel), safety_(s.safety), sent_(kSentRing) {
  if (set_.keep_log) log_.reserve(kLogRows);
}

void ForceLoop::note_sent(std::uint64_t tick, const Vec3& stylus_m) {
  std::lock_guard<std::mutex> lock(mutex_);
  sent_[tick % kSentRing] = Sent{tick, stylus_m};
}

void ForceLoop::on_feed(double tension_n, double stiffness_n_m, const Vec3& direction, std::uint64_t feed_tick,
                        std::uint64_t input_tick, double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  LineFeed f;
  f.tension_n = tension_n;
  f.stiffness_n_m = stiffness_n_m;
  f.direction = direction;
  // Where the stylus was for the hand the host placed: the input it applied, if still known;
  // else where it is now (the model then starts from the fed tension).
  const Sent& s = sent_[input_tick % kSentRing];
  f.stylus_ref_m = s.tick == input_tick ? s.stylus_m : latest_.position_m;
  if (!std::isfinite(tension_n) || !std::isfinite(stiffness_n_m) || !direction.allFinite()) {
    // A feed that is not a number is no feed: the watchdog takes the force down.
    return;
  }
  model_.refresh(f, now_s, latest_.position_m);
  last_feed_s_ = now_s;
  feed_tension_n_ = tension_n;
  feed_tick_ = feed_tick;
  ++feeds_;
}

void ForceLoop::on_cut() {
  std::lock_guard<std::mutex> lock(mutex_);
  cut_ = true;
}

void ForceLoop::enable(double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  safety_.enable(now_s);
}

Vec3 ForceLoop::servo(const haptics::DeviceReading& r, double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  latest_ = r;
  haptics::Hazard hazard = haptics::Hazard::None;
  Vec3 want = Vec3::Zero();
  if (cut_) {
    hazard = haptics::Hazard::Cut;
  } else if (last_feed_s_ >= 0.0 && now_s - last_feed_s_ > set_.safety.stale_after_s) {
    hazard = haptics::Hazard::Stale;
  } else if (!r.position_m.allFinite()) {
    hazard = haptics::Hazard::NotFinite;
  } else {
    want = model_.force(r.position_m, now_s);
  }
  const Vec3 out = safety_.filter(want, now_s, hazard);
  if (set_.keep_log && log_.size() < log_.capacity())
    log_.push_back(ForceLogRow{now_s, feed_tick_, feed_tension_n_, out.norm(), want.allFinite() ? want.norm() : -1.0});
  return out;
}

haptics::DeviceReading ForceLoop::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

Vec3 ForceLoop::displayed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return safety_.last();
}

ForceLoopSummary ForceLoop::summary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  ForceLoopSummary s;
  s.safety = safety_.counts();
  s.clamp_n = set_.safety.clamp_n;
  s.force_scale = set_.feel.force_scale;
  s.coupling_stiffness_n_m = set_.feel.coupling_stiffness_n_m;
  s.feeds = feeds_;
  return s;
}

}  // namespace kenka::client
