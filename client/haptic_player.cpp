#include "client/haptic_player.hpp"

#include <unistd.h>

#include <chrono>
#include <stdexcept>

#include "client/browser_device.hpp"
#include "kenka/haptics/force_safety.hpp"
#include "kenka/haptics/input_devices.hpp"
#include "kenka/haptics/phantom_device.hpp"
#include "kenka/haptics/sim_device.hpp"

namespace kenka::client {

namespace {

double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

HapticPlayer::HapticPlayer(const HapticSettings& settings) : set_(settings) {
  if (set_.device == "phantom") {
    device_ = std::make_unique<haptics::PhantomDevice>(set_.hd_library);
  } else if (set_.device == "gamepad") {
    device_ = std::make_unique<haptics::GamepadDevice>(set_.gamepad);
  } else if (set_.device == "keyboard") {
    // Without a terminal no key could ever come: the slot would be taken and played by nobody.
    if (!::isatty(0))
      throw haptics::DeviceError(
          "standard input is not a terminal, and the keyboard device reads its keys from one: run kenka join in "
          "a terminal, or choose another --device");
    device_ = std::make_unique<haptics::KeyboardDevice>(0);
  } else if (set_.device == "browser") {
    auto d = std::make_unique<BrowserDevice>();
    browser_ = d.get();
    device_ = std::move(d);
  } else if (set_.device == "sim") {
    auto d = std::make_unique<haptics::SimDevice>();
    d->set_servo_priority(set_.servo_priority);
    sim_ = d.get();
    device_ = std::move(d);
  } else {
    throw std::invalid_argument("unknown device '" + set_.device + "' (sim, phantom, gamepad, keyboard, browser)");
  }
}

HapticPlayer::~HapticPlayer() {
  if (started_) device_->stop();
}

double HapticPlayer::now_s() const {
  return steady_s() - t0_s_;
}

void HapticPlayer::start(const MatchClient& client) {
  t0_s_ = steady_s();
  const haptics::DeviceLimits lim = device_->limits();
  ForceLoopSettings& fs = loop_settings_;
  fs.feel.force_scale = set_.force_scale;
  const int p = client.player();
  const auto& gp = client.world().model().ground_players.players;
  const double match_scale = p >= 0 && p < static_cast<int>(gp.size()) ? gp[p].workspace_scale : 5.0;
  fs.feel.world_per_device = match_scale * set_.reach;
  fs.feel.coupling_stiffness_n_m = coupling_stiffness_for(lim);
  fs.feel.blend_s = 1.0 / client.snapshot_hz();
  fs.safety = haptics::safety_for(lim.max_continuous_force_n);
  fs.keep_log = set_.keep_log;
  loop_ = std::make_unique<ForceLoop>(fs);
  ForceLoop* l = loop_.get();
  l->enable(now_s());
  // Stopped before the loop it calls goes (in stop() or, on any way out, the destructor).
  started_ = true;
  device_->start([this, l](const haptics::DeviceReading& r) { return l->servo(r, now_s()); });
}

void HapticPlayer::update(const MatchClient& c) {
  if (c.player() < 0) return;
  if (c.haptic_feeds() != feeds_seen_) {
    feeds_seen_ = c.haptic_feeds();
    const HapticSample& h = c.haptic();
    loop_->on_feed(h.tension_n, h.stiffness_n_m, h.direction, h.tick, h.input_tick, now_s());
    transit_ms_.push_back(h.transit_ms);
  }
  const State& st = c.world().state();
  if (!cut_told_ && c.player() < static_cast<int>(st.fliers.size()) && st.fliers[c.player()].line_cut) {
    loop_->on_cut();
    cut_told_ = true;
  }
}

PlayerInput HapticPlayer::input(const PlayerInput& want, std::uint64_t tick) {
  // The controller's hand aims the stylus (through the virtual hand); the stylus, pushed by the
  // line, is the input. Its buttons are the reel.
  if (sim_) {
    haptics::HandCommand cmd;
    cmd.aim_m = want.workspace_m / set_.reach;
    cmd.buttons = want.reel_rate_m_s > 0.05 ? haptics::kButton1 : want.reel_rate_m_s < -0.05 ? haptics::kButton2 : 0u;
    sim_->command(cmd);
  }
  const haptics::DeviceReading r = loop_->latest();
  PlayerInput in;
  in.workspace_m = (set_.reach * r.position_m)
                       .cwiseMax(Vec3::Constant(-kWorkspaceClamp_m))
                       .cwiseMin(Vec3::Constant(kWorkspaceClamp_m));
  in.reel_rate_m_s = (r.buttons & haptics::kButton1)   ? set_.reel_speed_m_s
                     : (r.buttons & haptics::kButton2) ? -set_.reel_speed_m_s
                                                       : 0.0;
  in.walk_m_s = set_.legs_auto ? want.walk_m_s : Vec2::Zero();
  in.buttons = r.buttons;
  loop_->note_sent(tick, r.position_m);
  return in;
}

ForceLoopSummary HapticPlayer::stop() {
  device_->stop();
  started_ = false;
  ForceLoopSummary f = loop_->summary();
  f.servo = device_->servo_stats();
  return f;
}

}  // namespace kenka::client
