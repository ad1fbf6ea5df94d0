// The line end the stylus feels: its stiffness through the virtual coupling, a feed blended in
// without a step, and passivity by Colgate's condition at the 1 kHz servo rate.
#include "client/line_end_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "client/force_loop.hpp"
#include "kenka/haptics/force_safety.hpp"
#include "kenka/haptics/sim_device.hpp"

namespace kenka::client {
namespace {

LineFeed feed(double tension_n, double stiffness_n_m) {
  LineFeed f;
  f.tension_n = tension_n;
  f.stiffness_n_m = stiffness_n_m;
  f.direction = Vec3(0.6, 0.0, 0.8);
  return f;
}

// Two springs in series: k K_c / (k + K_c) (the coupling is the second spring).
TEST(LineEndModel, ShowsTheLinesStiffnessThroughTheCoupling) {
  LineFeel feel;
  feel.force_scale = 0.02;
  feel.world_per_device = 5.0;
  feel.coupling_stiffness_n_m = 500.0;
  LineEndModel m(feel);
  m.refresh(feed(30.0, 2000.0), 0.0, Vec3::Zero());  // the line: 0.02 x 5 x 2000 = 200 N/m at the stylus
  EXPECT_NEAR(m.displayed_stiffness_n_m(), 200.0 * 500.0 / 700.0, 1e-9);
  const Vec3 f0 = m.force(Vec3::Zero(), 1.0);
  EXPECT_NEAR(f0.norm(), 0.6, 1e-12);  // beta_F T
  EXPECT_NEAR(f0.normalized().dot(Vec3(0.6, 0, 0.8)), 1.0, 1e-12);
  // 2 mm pulled away from the kite: the pull grows by k_shown x 2 mm.
  const Vec3 away = -0.002 * Vec3(0.6, 0.0, 0.8);
  EXPECT_NEAR(m.force(away, 1.0).norm() - 0.6, 0.002 * 200.0 * 500.0 / 700.0, 1e-12);
  // Pushed towards the kite far enough, the line goes slack: it never pushes.
  EXPECT_EQ(m.force(-100.0 * away, 1.0), Vec3::Zero());
}

TEST(LineEndModel, BlendsANewFeedInWithoutAStep) {
  LineFeel feel;
  feel.force_scale = 0.02;
  feel.blend_s = 1.0 / 60.0;
  LineEndModel m(feel);
  m.refresh(feed(20.0, 100.0), 0.0, Vec3::Zero());
  const double before = m.force(Vec3::Zero(), 0.010).norm();
  m.refresh(feed(40.0, 100.0), 0.010, Vec3::Zero());
  EXPECT_NEAR(m.force(Vec3::Zero(), 0.010).norm(), before, 1e-12) << "no step when the feed changes";
  EXPECT_NEAR(m.force(Vec3::Zero(), 0.010 + 0.5 / 60.0).norm(), 0.5 * (0.4 + 0.8), 1e-9) << "halfway";
  EXPECT_NEAR(m.force(Vec3::Zero(), 0.010 + 1.0 / 60.0).norm(), 0.8, 1e-12) << "there after one interval";
}

// Colgate and Schenkel (1997), "Passivity of a class of sampled-data systems: application to
// haptic interfaces", J. Robotic Systems 14(1): a virtual spring K held for a sample period T
// on a device with viscous damping b is passive when b > K T / 2. Over a closed motion the
// zero-order-held spring does work (K/2) sum(dx^2) on the device (exactly: sum F_k dx_k with
// F_k = -K x_k telescopes to that), which the mechanism's damping, b sum(dx^2) / T, must beat.
// Here the simulated Omni (b = 0.51 N s/m) is moved back and forth by its virtual hand
// against a stiff line: the energy the device gains, its displayed force's work less what its
// damping dissipates, is what the coupling injected.
struct Cycle {
  double injected_j, predicted_j;
};
Cycle back_and_forth(double coupling_n_m) {
  haptics::DeviceLimits lim = haptics::omni_limits();
  haptics::SimDevice dev(lim);
  LineFeel feel;
  feel.force_scale = 0.02;
  feel.world_per_device = 5.0;
  feel.coupling_stiffness_n_m = coupling_n_m;
  LineEndModel m(feel);
  const Vec3 d(0.0, 0.6, 0.8);
  LineFeed f;
  f.tension_n = 25.0;     // 0.5 N at the stylus: the line stays taut through the motion
  f.stiffness_n_m = 1e7;  // far stiffer than the coupling: the stylus feels K_c
  f.direction = d;
  m.refresh(f, 0.0, Vec3::Zero());
  // Settle at rest against the pull, then twenty cycles of up to +-0.1 mm along the line at
  // 5 Hz under a Hann window (the stylus starts and ends at rest where it began), then rest.
  const double amp = 1e-4, hz = 5.0, T = 1e-3, settle_s = 1.0, move_s = 4.0;
  dev.set_script([&](double t) {
    const double u = std::clamp((t - settle_s) / move_s, 0.0, 1.0);
    const double window = std::sin(kPi * u) * std::sin(kPi * u);
    return haptics::HandCommand{-amp * window * std::sin(2 * kPi * hz * (t - settle_s)) * d, 0};
  });
  double sum_dx2 = 0.0;
  Vec3 x = dev.reading().position_m;
  haptics::SimEnergy e0;
  const int settle = static_cast<int>(settle_s / T), end = static_cast<int>((settle_s + move_s + 1.0) / T);
  for (int i = 0; i < end; ++i) {
    if (i == settle) e0 = dev.energy();
    const Vec3 force = m.force(x, 1.0);
    const Vec3 next = dev.step(force, T).position_m;
    if (i >= settle) sum_dx2 += (next - x).squaredNorm();
    x = next;
  }
  const haptics::SimEnergy e = dev.energy();
  const double k = m.displayed_stiffness_n_m();
  const double injected = (e.device_work_j - e0.device_work_j) - (e.mechanism_loss_j - e0.mechanism_loss_j);
  return {injected, (0.5 * k - lim.damping_n_s_m / T) * sum_dx2};
}

TEST(LineEndModel, TheCouplingIsPassiveOnTheOmniBelowColgatesBound) {
  const double k = coupling_stiffness_for(haptics::omni_limits());
  EXPECT_NEAR(k, 510.0, 1e-9);  // half of 2 b / T = 1020 N/m, and of the maker's stiffness
  const Cycle c = back_and_forth(k);
  EXPECT_LT(c.injected_j, 0.0) << "the device gained energy from the coupling";
  EXPECT_NEAR(c.injected_j, c.predicted_j, 0.05 * std::abs(c.predicted_j));
}

TEST(LineEndModel, AboveColgatesBoundTheSameMotionInjectsEnergy) {
  // Three times the bound: the test would catch a coupling chosen too stiff.
  const Cycle c = back_and_forth(3.0 * 1020.0);
  EXPECT_GT(c.injected_j, 0.0);
  EXPECT_NEAR(c.injected_j, c.predicted_j, 0.05 * std::abs(c.predicted_j));
}

}  // namespace
}  // namespace kenka::client
