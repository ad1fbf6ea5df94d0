// The simulated device against the closed-form motion of a damped oscillator, and the
// workspace's stops.
#include "kenka/haptics/sim_device.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kenka::haptics {
namespace {

// A step of the aim: x(t) of m x'' + c x' + k x = k a from rest at 0, underdamped (any
// vibrations text, e.g. Thomson and Dahleh, Theory of Vibration, sec. 2.5):
// x = a [1 - e^(-z w t) (cos(wd t) + z / sqrt(1 - z^2) sin(wd t))], wd = w sqrt(1 - z^2).
TEST(SimDevice, AStepOfTheAimFollowsTheDampedOscillator) {
  DeviceLimits lim = omni_limits();
  lim.damping_n_s_m = 0.0;  // the hand's damper alone, so that the closed form applies as is
  SimHand hand;
  hand.damping_ratio = 0.3;
  SimDevice dev(lim, hand);
  const double m = dev.moving_mass_kg(), k = hand.stiffness_n_m, z = hand.damping_ratio;
  const double w = std::sqrt(k / m), wd = w * std::sqrt(1.0 - z * z), a = 0.02;
  dev.command({Vec3(a, 0, 0), 0});
  double worst = 0.0;
  for (int i = 1; i <= 300; ++i) {
    const double x = dev.step(Vec3::Zero(), 1e-3).position_m.x();
    const double t = i * 1e-3;
    const double want =
        a * (1.0 - std::exp(-z * w * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t)));
    worst = std::max(worst, std::abs(x - want));
  }
  EXPECT_LT(worst, 0.005 * a) << "largest departure from the closed form";
}

// A constant force F on the held stylus deflects it by F / k at rest (the arm's spring).
TEST(SimDevice, TheHandGivesUnderAForceAsItsSpringSays) {
  SimDevice dev;
  const Vec3 f(0.0, 0.0, 0.5);
  DeviceReading r;
  for (int i = 0; i < 3000; ++i) r = dev.step(f, 1e-3);
  EXPECT_NEAR(r.position_m.z(), 0.5 / SimHand{}.stiffness_n_m, 1e-6);
  EXPECT_NEAR(r.velocity_m_s.norm(), 0.0, 1e-6);
}

TEST(SimDevice, TheStylusStopsAtTheWorkspacesEdge) {
  SimDevice dev;
  dev.command({Vec3(1.0, -1.0, 1.0), kButton2});
  DeviceReading r;
  for (int i = 0; i < 2000; ++i) r = dev.step(Vec3::Zero(), 1e-3);
  const Vec3 half = omni_limits().workspace_half_m;
  EXPECT_DOUBLE_EQ(r.position_m.x(), half.x());
  EXPECT_DOUBLE_EQ(r.position_m.y(), -half.y());
  EXPECT_DOUBLE_EQ(r.position_m.z(), half.z());
  EXPECT_EQ(r.buttons, kButton2);
}

// The threaded servo loop runs the callback and steps the device with its force (no timing is
// judged here: that is the benchmark's).
TEST(SimDevice, ItsServoThreadCallsTheLoopAndFeelsTheForce) {
  SimDevice dev;
  std::atomic<int> calls{0};
  dev.start([&](const DeviceReading&) {
    ++calls;
    return Vec3(0.0, 0.0, 0.4);
  });
  while (calls.load() < 200) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  dev.stop();
  EXPECT_GT(dev.reading().position_m.z(), 0.0) << "the force pushed the stylus up";
  EXPECT_GE(dev.servo_stats().ticks, 200u);
}

}  // namespace
}  // namespace kenka::haptics
