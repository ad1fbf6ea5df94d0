// The simulated device: a virtual hand on a virtual stylus. The stylus (the device's tip mass)
// and the hand holding it move as one mass; the hand pulls it towards where its player aims
// through the arm's spring and damper, the mechanism damps it, and the force the device displays
// pushes it. Used by tests (stepped directly, deterministic), by `kenka join --device sim` and by
// bots that play through the haptic path (stepped by a 1 kHz servo thread).
#pragma once

#include <functional>
#include <mutex>

#include "kenka/haptics/device.hpp"
#include "kenka/haptics/servo_thread.hpp"

namespace kenka::haptics {

// The hand: a human arm holding a posture is a spring of some hundreds of N/m at the hand
// (Mussa-Ivaldi, Hogan and Bizzi 1985, J. Neurosci. 5(10):2732); damped near critically.
struct SimHand {
  double mass_kg = 0.2;          // hand and fingers, on top of the device's tip mass
  double stiffness_n_m = 400.0;  // the arm's spring towards the aim
  double damping_ratio = 0.7;    // of that spring with the whole moving mass
  int substeps = 10;             // per step: 0.1 ms at 1 kHz
};

struct HandCommand {
  Vec3 aim_m = Vec3::Zero();
  std::uint32_t buttons = 0;
};

// Work done on the stylus, for the passivity tests.
struct SimEnergy {
  double device_work_j = 0.0;     // by the displayed force
  double mechanism_loss_j = 0.0;  // dissipated by the mechanism's damping
};

class SimDevice final : public Device {
 public:
  explicit SimDevice(DeviceLimits limits = omni_limits(), SimHand hand = {}, double tip_mass_kg = kOmniTipMass_kg);
  ~SimDevice() override { stop(); }

  // Where the hand aims now (from a bot or a person's script), from any thread.
  void command(const HandCommand& c);
  // Or a script the servo thread asks each tick (replaces command()).
  void set_script(std::function<HandCommand(double t_s)> script);
  // The servo thread's SCHED_FIFO priority (1..99), or 0 for normal scheduling; before start().
  void set_servo_priority(int priority) { priority_ = priority; }
  // Puts the stylus somewhere at rest (before a test's motion).
  void place(const Vec3& position_m);

  // One step of `dt_s` with the device displaying `force_n`; returns the reading after it.
  DeviceReading step(const Vec3& force_n, double dt_s);
  DeviceReading reading() const;
  SimEnergy energy() const;
  double moving_mass_kg() const { return mass_kg_; }

  std::string name() const override { return "simulated Omni (virtual hand)"; }
  DeviceLimits limits() const override { return limits_; }
  void start(ServoCallback servo) override;
  void stop() override;
  ServoStats servo_stats() const override { return thread_.stats(); }

 private:
  DeviceLimits limits_;
  SimHand hand_;
  double mass_kg_, hand_damping_n_s_m_;
  mutable std::mutex mutex_;
  HandCommand command_;
  std::function<HandCommand(double)> script_;
  DeviceReading state_;
  SimEnergy energy_;
  ServoThread thread_;
  int priority_ = 80;
};

}  // namespace kenka::haptics
