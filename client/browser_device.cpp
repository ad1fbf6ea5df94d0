#include "client/browser_device.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "kenka/haptics/input_devices.hpp"

namespace kenka::client {

bool parse_browser_control(std::string_view text, haptics::DeviceReading& out, std::string& why) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return why = "not a JSON object", false;
  if (j.size() != 2 || !j.contains("stylus") || !j.contains("buttons"))
    return why = "wants exactly {\"stylus\":[x,y,z],\"buttons\":B}", false;
  const nlohmann::json& s = j["stylus"];
  if (!s.is_array() || s.size() != 3) return why = "stylus is not three numbers", false;
  const Vec3 half = haptics::no_force_limits().workspace_half_m;
  Vec3 p;
  for (int a = 0; a < 3; ++a) {
    if (!s[a].is_number()) return why = "stylus is not three numbers", false;
    p[a] = s[a].get<double>();
    if (!std::isfinite(p[a]) || std::abs(p[a]) > half[a] * (1.0 + 1e-9))
      return why = "stylus outside the workspace", false;
  }
  const nlohmann::json& b = j["buttons"];
  if (!b.is_number_integer() || b.get<long long>() < 0 || b.get<long long>() > 2)
    return why = "buttons is not 0, 1 or 2", false;
  out.position_m = p;
  out.velocity_m_s = Vec3::Zero();
  out.buttons = static_cast<std::uint32_t>(b.get<long long>());
  return true;
}

bool BrowserDevice::take(std::string_view text) {
  haptics::DeviceReading r;
  std::string why;
  if (!parse_browser_control(text, r, why)) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  state_.position_m = r.position_m;
  state_.buttons = r.buttons;
  controlled_.store(true);
  return true;
}

void BrowserDevice::page_gone() {
  std::lock_guard<std::mutex> lock(mutex_);
  state_.buttons = 0;
}

haptics::DeviceReading BrowserDevice::reading() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

haptics::DeviceLimits BrowserDevice::limits() const {
  return haptics::no_force_limits();
}

void BrowserDevice::start(haptics::ServoCallback servo) {
  thread_.start(
      [this, servo = std::move(servo)](double t_s) {
        haptics::DeviceReading r = reading();
        r.t_s = t_s;
        servo(r);
      },
      1e-3, 0);
}

}  // namespace kenka::client
