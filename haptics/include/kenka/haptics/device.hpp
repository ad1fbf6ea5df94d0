// A force device held by a player: where its stylus is, its buttons, the force it displays,
// and what it can safely do. Implemented by the PHANTOM backend (OpenHaptics HD, loaded at
// run time) and by the simulated device.
//
// Frame: the device's workspace as kenka's player input uses it (metres, x right, y forward,
// away from the player, z up, origin at the workspace's centre). Forces in newtons on the hand.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "kenka/haptics/servo_stats.hpp"
#include "kenka/math.hpp"

namespace kenka::haptics {

// A device that could not be opened or failed while running; the message names the library,
// the call and the device's own error text.
class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DeviceLimits {
  Vec3 workspace_half_m = Vec3::Constant(0.05);  // the usable box about the centre
  double max_force_n = 0.0;                      // nominal peak
  double max_continuous_force_n = 0.0;           // what it may display for as long as it likes
  double max_stiffness_n_m = 0.0;                // the stiffest spring it renders stably
  // The mechanism's own viscous damping, for Colgate's passivity bound (K < 2 b / T); 0 where
  // the maker does not say.
  double damping_n_s_m = 0.0;
};

// The PHANTOM Omni, from SensAble's specification sheet (PHANTOM Omni, 2004): usable workspace
// 160 W x 120 H x 70 D mm; maximum exertable force 3.3 N; continuous exertable force (24 h)
// 0.88 N; stiffness X 1.26, Y 2.31, Z 1.02 N/mm (the least is kept); apparent mass at the tip
// 45 g. Its damping is not published: 0.51 N s/m is what makes the maker's stiffness the
// Colgate bound at 1 kHz (b = K T / 2 with K = 1.02 N/mm, T = 1 ms).
DeviceLimits omni_limits();
constexpr double kOmniTipMass_kg = 0.045;

struct DeviceReading {
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_m_s = Vec3::Zero();
  std::uint32_t buttons = 0;  // bit 0: the first (front) button, bit 1: the second
  double t_s = 0.0;           // since the servo loop started, by the steady clock
};
constexpr std::uint32_t kButton1 = 1u, kButton2 = 2u;

// Called once a servo tick (1 kHz) in the device's servo thread with the newest reading; returns
// the force to display. Must not block.
using ServoCallback = std::function<Vec3(const DeviceReading&)>;

class Device {
 public:
  virtual ~Device() = default;
  virtual std::string name() const = 0;
  virtual DeviceLimits limits() const = 0;
  // Starts the 1 kHz servo loop with force output enabled; `servo` runs in it until stop().
  virtual void start(ServoCallback servo) = 0;
  // Displays zero force, stops the loop and waits for it; safe to call twice.
  virtual void stop() = 0;
  // Servo timing so far: the period between successive callbacks.
  virtual ServoStats servo_stats() const = 0;
  // The player asked, on the device itself, to leave the match (the keyboard's q).
  virtual bool wants_to_leave() const { return false; }
  // Whether it displays force at all (the keyboard and the gamepad only move the hand).
  bool displays_force() const { return limits().max_continuous_force_n > 0.0; }
};

}  // namespace kenka::haptics
