// The browser as a device (issue #32, `kenka join --device browser`): the player's page sends
// the stylus position and the reel buttons over the view's WebSocket, from the keyboard (the
// terminal keyboard's mapping: arrows, w and s 5 mm a press, o and i reel, space stops, c
// centres) or any gamepad the browser sees (the gamepad device's mapping). No force.
//
// The page's messages are untrusted: parse_browser_control takes exactly
// {"stylus":[x,y,z],"buttons":B} with finite metres inside the workspace and B one of 0 (stop),
// 1 (let out), 2 (reel in); anything else is refused with why, and the server counts it as
// dropped. Only the first page open controls (PlayerView sends only its messages here); when
// that page goes, the hand stops where it is and the reel stops.
#pragma once

#include <atomic>
#include <mutex>
#include <string>
#include <string_view>

#include "kenka/haptics/device.hpp"
#include "kenka/haptics/servo_thread.hpp"

namespace kenka::client {

// Decodes one control message; false with `why` set (and `out` untouched) when it is not one.
bool parse_browser_control(std::string_view text, haptics::DeviceReading& out, std::string& why);

class BrowserDevice final : public haptics::Device {
 public:
  BrowserDevice() = default;
  ~BrowserDevice() override { stop(); }
  BrowserDevice(const BrowserDevice&) = delete;
  BrowserDevice& operator=(const BrowserDevice&) = delete;

  // A message from the controlling page: taken, or refused (false).
  bool take(std::string_view text);
  // The controlling page has gone: the hand stays, the reel stops.
  void page_gone();
  haptics::DeviceReading reading() const;
  bool ever_controlled() const { return controlled_.load(); }

  std::string name() const override { return "browser"; }
  haptics::DeviceLimits limits() const override;
  void start(haptics::ServoCallback servo) override;
  void stop() override { thread_.stop(); }
  haptics::ServoStats servo_stats() const override { return thread_.stats(); }

 private:
  mutable std::mutex mutex_;
  haptics::DeviceReading state_;
  std::atomic<bool> controlled_{false};
  haptics::ServoThread thread_;
};

}  // namespace kenka::client
