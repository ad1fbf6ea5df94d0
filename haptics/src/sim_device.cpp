#include "kenka/haptics/sim_device.hpp"

#include <algorithm>
#include <cmath>

namespace kenka::haptics {

DeviceLimits omni_limits() {
  DeviceLimits l;
  l.workspace_half_m = Vec3(0.080, 0.035, 0.060);  // 160 W x 70 D x 120 H mm: x, y forward, z up
  l.max_force_n = 3.3;
  l.max_continuous_force_n = 0.88;
  l.max_stiffness_n_m = 1020.0;
  l.damping_n_s_m = 0.51;
  return l;
}

SimDevice::SimDevice(DeviceLimits limits, SimHand hand, double tip_mass_kg)
    : limits_(limits), hand_(hand), mass_kg_(tip_mass_kg + hand.mass_kg) {
  hand_damping_n_s_m_ = 2.0 * hand_.damping_ratio * std::sqrt(hand_.stiffness_n_m * mass_kg_);
}

void SimDevice::command(const HandCommand& c) {
  std::lock_guard<std::mutex> lock(mutex_);
  command_ = c;
}

void SimDevice::set_script(std::function<HandCommand(double)> script) {
  std::lock_guard<std::mutex> lock(mutex_);
  script_ = std::move(script);
}

void SimDevice::place(const Vec3& position_m) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_.position_m = position_m.cwiseMax(-limits_.workspace_half_m).cwiseMin(limits_.workspace_half_m);
  state_.velocity_m_s.setZero();
  command_.aim_m = state_.position_m;
}

DeviceReading SimDevice::step(const Vec3& force_n, double dt_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (script_) command_ = script_(state_.t_s);
  const int n = std::max(1, hand_.substeps);
  const double h = dt_s / n;
  Vec3& x = state_.position_m;
  Vec3& v = state_.velocity_m_s;
  for (int i = 0; i < n; ++i) {
    // Semi-implicit Euler (velocity first): symplectic for the spring, so the test's closed-form
    // comparison sees the damping the model has, not one the integrator adds.
    const Vec3 f =
        force_n + hand_.stiffness_n_m * (command_.aim_m - x) - hand_damping_n_s_m_ * v - limits_.damping_n_s_m * v;
    v += (h / mass_kg_) * f;
    const Vec3 was = x;
    x += h * v;
    // The mechanism's stops: the stylus cannot leave the workspace.
    for (int a = 0; a < 3; ++a) {
      if (std::abs(x[a]) > limits_.workspace_half_m[a]) {
        x[a] = std::copysign(limits_.workspace_half_m[a], x[a]);
        v[a] = 0.0;
      }
    }
    energy_.device_work_j += force_n.dot(x - was);
    energy_.mechanism_loss_j += limits_.damping_n_s_m * v.squaredNorm() * h;
  }
  state_.buttons = command_.buttons;
  state_.t_s += dt_s;
  return state_;
}

DeviceReading SimDevice::reading() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

SimEnergy SimDevice::energy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return energy_;
}

void SimDevice::start(ServoCallback servo) {
  stop();
  const double dt = 1e-3;
  thread_.start(
      [this, servo = std::move(servo), dt, force = Vec3(Vec3::Zero())](double t_s) mutable {
        DeviceReading r = reading();
        r.t_s = t_s;
        force = servo(r);
        if (!force.allFinite()) force.setZero();
        step(force, dt);
      },
      dt, priority_);
}

void SimDevice::stop() {
  thread_.stop();
}

}  // namespace kenka::haptics
