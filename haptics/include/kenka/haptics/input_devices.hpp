// Devices without force, for players who have no haptic device: a gamepad (the Linux joystick
// interface, /dev/input/js*) and the keyboard of the terminal kenka runs in. Each gives a stylus
// position in an Omni-sized workspace and the two buttons (reel out, reel in), polled by a
// 1 kHz ServoThread like the simulated device; their limits say they display no force, so the
// force loop's clamp is zero.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "kenka/haptics/device.hpp"
#include "kenka/haptics/servo_thread.hpp"

namespace kenka::haptics {

DeviceLimits no_force_limits();

// The Linux joystick API's event (linux/joystick.h): what a js device's read returns.
struct JsEvent {
  std::uint32_t time_ms;
  std::int16_t value;
  std::uint8_t type;    // 1 button, 2 axis; | 0x80 for the initial state
  std::uint8_t number;  // which button or axis
};
static_assert(sizeof(JsEvent) == 8, "the kernel's struct js_event is 8 bytes");

// Sticks to the stylus: axis 0 (left stick x) right, axis 1 (left stick y, up is negative)
// forward, axis 4 (right stick y, as most pads number it) up; button 0 lets line out,
// button 1 reels in. The stylus goes where the sticks point, across the whole workspace.
class GamepadDevice final : public Device {
 public:
  // Opens `path` (a /dev/input/js* device, or a file or FIFO of js events for tests). Throws
  // DeviceError naming the path and why it cannot be read.
  explicit GamepadDevice(const std::string& path = "/dev/input/js0");
  ~GamepadDevice() override;
  GamepadDevice(const GamepadDevice&) = delete;
  GamepadDevice& operator=(const GamepadDevice&) = delete;

  // Reads what is waiting (non-blocking) and applies it; the servo thread calls it each tick.
  void poll();
  DeviceReading reading() const;

  std::string name() const override { return "gamepad " + path_; }
  DeviceLimits limits() const override { return no_force_limits(); }
  void start(ServoCallback servo) override;
  void stop() override { thread_.stop(); }
  ServoStats servo_stats() const override { return thread_.stats(); }

 private:
  void apply(const JsEvent& e);
  std::string path_;
  int fd_ = -1;
  mutable std::mutex mutex_;
  double axis_[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::uint32_t buttons_ = 0;
  DeviceReading state_;
  unsigned char partial_[sizeof(JsEvent)];
  std::size_t partial_n_ = 0;
  ServoThread thread_;
};

// Keys of a terminal, decoded from the bytes it sends (arrows as ESC [ A..D).
enum class Key : std::uint8_t { Left, Right, Up, Down, Raise, Lower, ReelOut, ReelIn, StopReel, Centre, Quit };
class KeyDecoder {
 public:
  std::optional<Key> feed(char c);

 private:
  int escape_ = 0;  // 0 none, 1 after ESC, 2 after ESC [
};

// The keyboard: arrows move the stylus left, right, forward and back by 5 mm a press, w and s
// raise and lower it, o lets line out and i reels in until space; c centres the stylus; q asks
// to leave the match. Reads the terminal's standard input in raw mode (restored on stop), or
// any stream of bytes that is not a terminal (the tests'; kenka join refuses a keyboard without
// a terminal, where no key could ever come).
class KeyboardDevice final : public Device {
 public:
  explicit KeyboardDevice(int fd = 0);
  ~KeyboardDevice() override;
  KeyboardDevice(const KeyboardDevice&) = delete;
  KeyboardDevice& operator=(const KeyboardDevice&) = delete;

  void poll();
  DeviceReading reading() const;

  std::string name() const override { return "keyboard"; }
  DeviceLimits limits() const override { return no_force_limits(); }
  void start(ServoCallback servo) override;
  void stop() override;
  ServoStats servo_stats() const override { return thread_.stats(); }
  bool wants_to_leave() const override { return quit_.load(); }

  static constexpr double kStep_m = 0.005;

 private:
  void apply(Key k);
  int fd_;
  bool raw_ = false;
  unsigned char saved_termios_[64];  // struct termios, kept opaque here
  mutable std::mutex mutex_;
  KeyDecoder decoder_;
  DeviceReading state_;
  std::atomic<bool> quit_{false};
  ServoThread thread_;
};

}  // namespace kenka::haptics
