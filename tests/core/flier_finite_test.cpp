// The step's last line of defence (flier_finite.cpp): a flier is finite when every number of its
// kite and chains is, by IEEE 754 (an exponent field of all ones is an infinity or a NaN; x - x
// is +0 for every finite x and a NaN for those).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "step/stages.hpp"
#include "tests/fixture.hpp"

namespace kenka::detail {
namespace {

TEST(FlierFinite, FindsAnyInfinityOrNaNInAnyChainAndNothingElse) {
  FlyScenario sc;
  sc.design = test::design("rectangle");  // a line and two tails
  const Flight f = make_flight(sc, test::aero());
  const FlierState& good = f.state.fliers[0];
  ASSERT_TRUE(flier_finite(good));
  // Extreme finite numbers are finite: the largest, the smallest subnormal, negative zero.
  for (double finite : {std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                        std::numeric_limits<double>::denorm_min(), -0.0}) {
    FlierState s = good;
    s.line.x[3].y() = finite;
    s.tails[1].v[2].z() = finite;
    EXPECT_TRUE(flier_finite(s)) << finite;
  }
  const double bad_numbers[] = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::signaling_NaN()};
  for (double bad : bad_numbers) {
    for (int coordinate = 0; coordinate < 3; ++coordinate) {
      FlierState s = good;
      s.line.x.back()[coordinate] = bad;  // the last coordinate of the last node too
      EXPECT_FALSE(flier_finite(s)) << bad << " in the line's positions";
      s = good;
      s.line.v[0][coordinate] = bad;
      EXPECT_FALSE(flier_finite(s)) << bad << " in the line's velocities";
      s = good;
      s.tails[1].x[5][coordinate] = bad;
      EXPECT_FALSE(flier_finite(s)) << bad << " in a tail";
      s = good;
      s.kite.w_body[coordinate] = bad;
      EXPECT_FALSE(flier_finite(s)) << bad << " in the kite";
    }
  }
}

// In the world: every position finite and within the limit on each axis, velocities aside
// (a NaN velocity is flier_finite's to find).
TEST(FlierFinite, InTheWorldIsEveryPositionWithinTheLimit) {
  FlyScenario sc;
  sc.design = test::design("rectangle");
  const Flight f = make_flight(sc, test::aero());
  const FlierState& good = f.state.fliers[0];
  const double limit = f.model.world_limit_m;
  ASSERT_TRUE(flier_in_world(good, limit));
  FlierState s = good;
  s.line.x[4].x() = -limit;  // on the limit is in
  EXPECT_TRUE(flier_in_world(s, limit));
  s.line.x[4].x() = -std::nextafter(limit, 2 * limit);
  EXPECT_FALSE(flier_in_world(s, limit));
  s = good;
  s.tails[1].x.back().z() = 1e29;
  EXPECT_FALSE(flier_in_world(s, limit)) << "a tail";
  s = good;
  s.kite.x.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(flier_in_world(s, limit)) << "a NaN is nowhere";
  s = good;
  s.line.v[2].x() = 1e29;
  EXPECT_TRUE(flier_in_world(s, limit)) << "a velocity is no position";
}

}  // namespace
}  // namespace kenka::detail
