// The force loop between the feed and the device (issue #6): the felt pull follows the kite's
// (stronger wind, stronger pull; beta_F times the tension), and a cut line, a feed that stops
// or one that is not a number take the force to zero within 100 ms.
#include "client/force_loop.hpp"

#include <gtest/gtest.h>

#include "kenka/hand_feel.hpp"
#include "kenka/haptics/sim_device.hpp"
#include "tests/fixture.hpp"

namespace kenka::client {
namespace {

ForceLoopSettings settings(double beta) {
  ForceLoopSettings s;
  s.feel.force_scale = beta;
  s.feel.coupling_stiffness_n_m = coupling_stiffness_for(haptics::omni_limits());
  s.safety = haptics::safety_for(haptics::omni_limits().max_continuous_force_n);
  return s;
}

// A kite flown in the core for 20 s while the force loop runs at 1 kHz on the simulated Omni,
// fed at 60 Hz as the host feeds it; returns the mean felt pull and the mean beta_F T over
// the last 5 s.
struct Felt {
  double force_n, beta_tension_n;
};
Felt fly_and_feel(double wind_m_s, double beta) {
  FlyScenario sc;
  sc.design = test::design("rectangle");
  sc.wind_m_s = wind_m_s;
  sc.seconds = 20.0;
  Flight f = make_flight(sc, test::aero());
  haptics::SimDevice dev;
  ForceLoop loop(settings(beta));
  loop.enable(0.0);
  double sum_f = 0.0, sum_t = 0.0;
  int n = 0;
  const std::uint64_t ticks = static_cast<std::uint64_t>(sc.seconds / sc.dt_s);
  for (std::uint64_t tick = 0; tick < ticks; ++tick) {
    test::fly_ticks(sc, f, 1);
    const FlierState& fl = f.state.fliers[0];
    if (tick % 2 == 0) {  // 60 Hz, what the host feeds
      const HandFeel feel = hand_feel(f.model.fliers[0], fl);
      loop.on_feed(feel.tension_n, feel.stiffness_n_m, feel.direction, tick, tick, tick * sc.dt_s);
    }
    // The servo ticks of this 1/120 s.
    for (int ms = 0; ms < 8; ++ms) {
      const double t = tick * sc.dt_s + ms * 1e-3;
      const Vec3 force = loop.servo(dev.reading(), t);
      dev.step(force, 1e-3);
      if (t > sc.seconds - 5.0) {
        sum_f += force.norm();
        sum_t += beta * hand_tension_n(fl);
        ++n;
      }
    }
  }
  return {sum_f / n, sum_t / n};
}

TEST(ForceLoop, StrongerWindGivesAStrongerPullOfBetaTimesTheTension) {
  const double beta = 0.008;  // below the clamp in both winds
  const Felt light = fly_and_feel(4.0, beta), strong = fly_and_feel(8.0, beta);
  EXPECT_GT(strong.force_n, 1.5 * light.force_n);
  // The paper's section 4.2: the hand feels beta_F F_spring (here within 3 %: the blend's lag
  // and the stylus's small give).
  EXPECT_NEAR(light.force_n, light.beta_tension_n, 0.03 * light.beta_tension_n);
  EXPECT_NEAR(strong.force_n, strong.beta_tension_n, 0.03 * strong.beta_tension_n);
}

// Steady pull, then something goes wrong at t = 2 s; returns how long until zero (s).
double zero_after(const std::function<void(ForceLoop&, double)>& wrong, bool keep_feeding) {
  haptics::SimDevice dev;
  ForceLoop loop(settings(0.02));
  loop.enable(0.0);
  double t = 0.0, since = -1.0;
  for (int i = 0; i < 3000; ++i, t += 1e-3) {
    if (i % 17 == 0 && (t < 2.0 || keep_feeding)) loop.on_feed(40.0, 100.0, Vec3(0, 0.5, 0.8), i, i, t);
    if (i == 2000) wrong(loop, t);
    const Vec3 f = loop.servo(dev.reading(), t);
    dev.step(f, 1e-3);
    if (i == 1999) {
      EXPECT_NEAR(f.norm(), 0.8, 1e-3) << "pulling before";
    }
    if (i >= 2000 && f.norm() == 0.0 && since < 0.0) since = t - 2.0;
  }
  return since;
}

TEST(ForceLoop, ACutLineGivesZeroForceWithin100Ms) {
  const double s = zero_after([](ForceLoop& l, double) { l.on_cut(); }, true);
  EXPECT_GE(s, 0.0);
  EXPECT_LT(s, 0.1);
}

TEST(ForceLoop, AFeedThatStopsGivesZeroForceWithin100Ms) {
  const double s = zero_after([](ForceLoop&, double) {}, false);
  EXPECT_GE(s, 0.0);
  EXPECT_LT(s, 0.1);
}

TEST(ForceLoop, AFeedThatIsNotANumberIsNoFeed) {
  const double s = zero_after(
      [](ForceLoop& l, double t) {
        for (int k = 0; k < 200; ++k) l.on_feed(std::nan(""), 100.0, Vec3(0, 0, 1), 9999, 9999, t + k * 0.017);
      },
      false);
  EXPECT_GE(s, 0.0);
  EXPECT_LT(s, 0.1);
}

// The feed's reference: the stylus where it was for the input the host applied, so that a pull
// made since then is felt at once through the model (not a network round trip later).
TEST(ForceLoop, APullSinceTheAppliedInputIsFeltAtOnce) {
  ForceLoop loop(settings(0.02));
  loop.enable(-10.0);
  haptics::DeviceReading r;
  loop.note_sent(100, Vec3::Zero());
  loop.servo(r, 0.0);
  loop.on_feed(20.0, 1000.0, Vec3(0, 0, 1), 101, 100, 0.0);
  r.position_m = Vec3(0, 0, -0.002);  // 2 mm down, away from the kite above
  Vec3 f;
  for (int i = 1; i <= 40; ++i) f = loop.servo(r, i * 1e-3);
  const double k = 0.02 * 5.0 * 1000.0, kc = coupling_stiffness_for(haptics::omni_limits());
  EXPECT_NEAR(f.norm(), 0.4 + 0.002 * k * kc / (k + kc), 1e-9);
}

}  // namespace
}  // namespace kenka::client
