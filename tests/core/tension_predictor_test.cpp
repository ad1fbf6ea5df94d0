// The line's last tension applied implicitly before the projection (tension_predictor.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/fixture.hpp"

namespace kenka {
namespace {

FlyScenario long_line() {
  FlyScenario sc;
  sc.design = test::design("rectangle");
  sc.line_m = 100.0;
  sc.segments = 200;
  return sc;
}

// In steady wind the flight tends to a static equilibrium, and the line next to the kite moves
// with the kite while it settles (the 100 m line still drifts slowly after 20 s). Before the
// predictor, the 20 nodes next to the kite kept a zigzag of 0.46 m/s (rms, relative to the
// kite) at two substeps: the projection's explicit step across the line, h^2 T / (m l) = 2.6
// against its stability limit of 1/2, until its nonlinearity held it.
TEST(TensionPredictor, TheLineNextToTheKiteIsStillInSteadyFlight) {
  for (int substeps : {1, 2}) {
    FlyScenario sc = long_line();
    sc.substeps = substeps;
    Flight f = make_flight(sc, test::aero());
    test::fly_ticks(sc, f, 20 * 120);
    double sum_sq = 0.0;
    int count = 0;
    for (int tick = 0; tick < 2 * 120; ++tick) {
      test::fly_ticks(sc, f, 1);
      const ChainState& line = f.state.fliers[0].line;
      for (int j = line.segments() - 20; j < line.segments(); ++j) {
        sum_sq += (line.v[j] - f.state.fliers[0].kite.v).squaredNorm();
        ++count;
      }
    }
    EXPECT_LT(std::sqrt(sum_sq / count), 0.05) << substeps << " substeps";
  }
}

// One substep of 1/120 s against eight of 1/960 s: the same equilibrium (the predictor and
// the projection together are first-order in h; without the predictor one substep flew with
// the tension 40 % low).
TEST(TensionPredictor, OneSubstepFliesAsEight) {
  FlightSummary result[2];
  for (int i = 0; i < 2; ++i) {
    FlyScenario sc = long_line();
    sc.seconds = 60.0;
    sc.substeps = i == 0 ? 1 : 8;
    Flight f = make_flight(sc, test::aero());
    result[i] = run_flight(sc, f);
    ASSERT_TRUE(result[i].settled) << sc.substeps << " substeps";
  }
  EXPECT_NEAR(result[0].elevation_deg, result[1].elevation_deg, 0.2);
  EXPECT_NEAR(result[0].hand_tension_n, result[1].hand_tension_n, 0.01 * result[1].hand_tension_n);
}

// A line that goes slack loses its tension at once: the projection takes back what the
// predictor pulled (a segment's multipliers may sum to zero, never below). The hand steps 2 m
// toward the kite in a tenth of a second; the slack line then carries little more than its
// own weight and drag (the 30 m line weighs 0.15 N).
TEST(TensionPredictor, ASlackLineLosesItsTension) {
  FlyScenario sc;
  sc.design = test::design("rectangle");
  Flight f = make_flight(sc, test::aero());
  test::fly_ticks(sc, f, 20 * 120);
  const double steady_n = hand_tension_n(f.state.fliers[0]);
  ASSERT_GT(steady_n, 10.0);
  const Vec3 hand0 = f.state.fliers[0].hand;
  const Vec3 toward = (f.state.fliers[0].kite.x - hand0).normalized();
  double least_n = steady_n;
  for (int tick = 1; tick <= 12; ++tick) {
    Inputs in = fly_inputs(sc, f, f.state.tick);
    in.fliers[0].hand_target = hand0 + toward * (2.0 * std::min(1.0, tick / 12.0));
    const StepReport r = step(f.model, f.state, in, f.workspace);
    ASSERT_TRUE(r.ok());
    least_n = std::min(least_n, hand_tension_n(f.state.fliers[0]));
  }
  EXPECT_LT(least_n, 0.1 * steady_n) << "steady " << steady_n << " N";
}

}  // namespace
}  // namespace kenka
