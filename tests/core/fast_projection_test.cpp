// The fast projection (fast_projection.cpp) through the shared kite: the tails are brought to
// length first, then the line, until a round moves nothing. Whatever order the chains take, what
// it promises is Goldenthal et al.'s stopping rule ("Efficient Simulation of Inextensible Cloth",
// SIGGRAPH 2007, Algorithm 1): every constraint within its tolerance when it stops (the line's,
// and the looser one of the tails), for every chain, since each correction of one chain moves
// the kite the others hang from.
#include <gtest/gtest.h>

#include <algorithm>

#include "kenka/chain.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

TEST(FastProjection, EveryChainOfTheKiteEndsEachTickWithinTheTolerance) {
  for (double wind : {6.0, 9.0}) {
    FlyScenario sc;
    sc.design = test::design("rectangle");  // two tails
    sc.line_m = 100.0;
    sc.segments = 200;
    sc.wind_m_s = wind;
    Flight f = make_flight(sc, test::aero());
    ASSERT_EQ(f.state.fliers[0].tails.size(), 2u);
    test::fly_ticks(sc, f, 20 * 120);
    const double tol = f.model.projection.strain_tolerance;
    const double tail_tol = f.model.projection.tail_strain_tolerance;
    double line_worst = 0.0, tail_worst = 0.0;
    for (int tick = 0; tick < 2 * 120; ++tick) {
      test::fly_ticks(sc, f, 1);
      const FlierState& s = f.state.fliers[0];
      line_worst = std::max(line_worst, max_strain(s.line));
      for (const ChainState& t : s.tails) tail_worst = std::max(tail_worst, max_strain(t));
    }
    // Aloft, with the line and tails taut: a kite down on the ground has slack chains.
    EXPECT_GT(f.state.fliers[0].kite.x.z(), 50.0) << wind << " m/s";
    EXPECT_LE(line_worst, tol) << wind << " m/s";
    EXPECT_LE(tail_worst, tail_tol) << wind << " m/s";
  }
}

}  // namespace
}  // namespace kenka
