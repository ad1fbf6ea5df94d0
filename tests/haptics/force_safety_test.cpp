// The safety stage: the clamp, the rate limit, the soft start, and zero force within 100 ms of
// a stale feed, a cut line or a NaN, whatever the force model asks (issue #6).
#include "kenka/haptics/force_safety.hpp"

#include <gtest/gtest.h>

#include "kenka/rng.hpp"

namespace kenka::haptics {
namespace {

constexpr double kTick_s = 1e-3;

TEST(ForceSafety, NeverExceedsTheClampNorJumpsMoreThanTheRateLimit) {
  ForceSafety s(safety_for(0.88));
  s.enable(0.0);
  Rng rng(7);
  Vec3 last = Vec3::Zero();
  double most = 0.0, fastest = 0.0;
  for (int i = 0; i < 20000; ++i) {
    // Wild requests: up to 20 N, in any direction, changing every tick; now and then a NaN.
    Vec3 want(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-20, 20));
    if (i % 997 == 0) want.x() = std::nan("");
    const Vec3 f = s.filter(want, i * kTick_s, Hazard::None);
    most = std::max(most, f.norm());
    fastest = std::max(fastest, (f - last).norm());
    last = f;
  }
  EXPECT_LE(most, 0.88 + 1e-12);
  EXPECT_LE(fastest, 0.88 / 25.0 + 1e-12);
  EXPECT_GT(s.counts().clamped, 0u);
  EXPECT_GT(s.counts().rate_limited, 0u);
  EXPECT_GT(s.counts().not_finite, 0u);
}

TEST(ForceSafety, StartsSoftly) {
  ForceSafety s(safety_for(0.88));
  s.enable(0.0);
  // Asked for the full clamp from the first tick: it ramps over the soft start.
  const Vec3 want(0, 0, 0.88);
  EXPECT_NEAR(s.filter(want, 0.25, Hazard::None).norm(), std::min(0.88 / 25.0, 0.88 * 0.25), 1e-12);
  for (int i = 1; i < 250; ++i) s.filter(want, 0.25 + i * kTick_s, Hazard::None);
  EXPECT_NEAR(s.filter(want, 0.5, Hazard::None).norm(), 0.44, 1e-9);
  for (int i = 1; i <= 600; ++i) s.filter(want, 0.5 + i * kTick_s, Hazard::None);
  EXPECT_NEAR(s.last().norm(), 0.88, 1e-12);
  EXPECT_GT(s.counts().soft_start, 0u);
}

TEST(ForceSafety, DisplaysNothingUntilEnabled) {
  ForceSafety s;
  EXPECT_EQ(s.filter(Vec3(0, 0, 0.5), 3.0, Hazard::None), Vec3::Zero());
}

// From the full clamp, each hazard brings the force to zero within 100 ms (here 25 ticks).
class Hazards : public ::testing::TestWithParam<Hazard> {};
TEST_P(Hazards, BringTheForceToZeroWithin100Ms) {
  ForceSafety s(safety_for(0.88));
  s.enable(0.0);
  double t = 0.0;
  for (; t < 2.0; t += kTick_s) s.filter(Vec3(0.3, 0, 0.9), t, Hazard::None);
  ASSERT_NEAR(s.last().norm(), 0.88, 1e-12);
  int ticks = 0;
  while (s.filter(Vec3(0.3, 0, 0.9), t, GetParam()).norm() > 0.0) {
    t += kTick_s;
    ASSERT_LT(++ticks, 100) << "still pulling after 100 ms";
  }
  EXPECT_LE(ticks, 25);
}
INSTANTIATE_TEST_SUITE_P(ForceSafety, Hazards, ::testing::Values(Hazard::Stale, Hazard::Cut, Hazard::NotFinite),
                         [](const ::testing::TestParamInfo<Hazard>& p) {
                           return p.param == Hazard::Stale ? "Stale" : p.param == Hazard::Cut ? "Cut" : "NotFinite";
                         });

}  // namespace
}  // namespace kenka::haptics
