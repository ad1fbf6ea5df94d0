// The step itself: determinism (bit-identical state hashes), snapshots as copies, input
// validation, and reeling line in and out while flying.
#include <gtest/gtest.h>

#include <limits>

#include "step/stages.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

FlyScenario standard() {
  FlyScenario sc;
  sc.design = test::design("rectangle");
  sc.seed = 3;
  return sc;
}

TEST(Step, TwoRunsGiveTheSameStateHash) {
  const FlyScenario sc = standard();
  Flight a = make_flight(sc, test::aero());
  Flight b = make_flight(sc, test::aero());
  test::fly_ticks(sc, a, 1200);
  test::fly_ticks(sc, b, 1200);
  EXPECT_EQ(state_hash(a.state), state_hash(b.state));
  // And a different seed gives a different state.
  FlyScenario other = sc;
  other.seed = 4;
  Flight c = make_flight(other, test::aero());
  test::fly_ticks(other, c, 1200);
  EXPECT_NE(state_hash(a.state), state_hash(c.state));
}

// Each hand held where it is.
Inputs hold(const Flight& f) {
  Inputs in;
  for (const FlierState& fs : f.state.fliers) in.fliers.push_back({fs.hand, 0.0});
  return in;
}

void expect_same_bits(const ChainState& a, const ChainState& b, const char* what) {
  ASSERT_EQ(a.x.size(), b.x.size()) << what;
  for (std::size_t j = 0; j < a.x.size(); ++j) {
    ASSERT_EQ(a.x[j], b.x[j]) << what << " node " << j;
    ASSERT_EQ(a.v[j], b.v[j]) << what << " node " << j;
  }
}

// A tick is run again with finer substeps only for the fliers that needed it and those that
// touch them (step.cpp): a kite flying 200 m away from a launch in a gale (which calls for a
// retry in its first tick) flies bit for bit as it does alone. Before, every flier was run
// again, and its substeps' rounding made it differ.
TEST(Step, ATickRunAgainForOneFlierLeavesTheOthersAsTheyWere) {
  FlyScenario sc = standard();
  sc.wind_m_s = 20.0;  // a gale: the straight line's launch jerks
  sc.seed = 0;
  Flight alone = make_flight(sc, test::aero());
  for (int k = 0; k < 600; ++k) ASSERT_TRUE(step(alone.model, alone.state, hold(alone), alone.workspace).ok());
  Flight both = alone;
  add_flier(sc, both);  // launched now, beside the one that flies
  FlierState& launched = both.state.fliers[1];
  const Vec3 aside(0.0, 200.0, 0.0);  // across the wind
  launched.hand += aside;
  launched.kite.x += aside;
  for (Vec3& x : launched.line.x) x += aside;
  for (ChainState& t : launched.tails) {
    for (Vec3& x : t.x) x += aside;
  }
  int refined_alone = 0, refined_both = 0;
  for (int k = 0; k < 120; ++k) {
    const StepReport ra = step(alone.model, alone.state, hold(alone), alone.workspace);
    const StepReport rb = step(both.model, both.state, hold(both), both.workspace);
    ASSERT_TRUE(ra.ok() && rb.ok());
    refined_alone += ra.refined_ticks;
    refined_both += rb.refined_ticks;
    const FlierState &a = alone.state.fliers[0], &b = both.state.fliers[0];
    expect_same_bits(a.line, b.line, "line");
    for (std::size_t t = 0; t < a.tails.size(); ++t) expect_same_bits(a.tails[t], b.tails[t], "tail");
    ASSERT_EQ(a.kite.x, b.kite.x) << "tick " << k;
    ASSERT_EQ(a.kite.v, b.kite.v) << "tick " << k;
    ASSERT_EQ(a.kite.q.coeffs(), b.kite.q.coeffs()) << "tick " << k;
    ASSERT_EQ(a.kite.w_body, b.kite.w_body) << "tick " << k;
  }
  EXPECT_EQ(refined_alone, 0);
  EXPECT_GT(refined_both, 0) << "the launch in a gale should call for a retry";
}

TEST(Step, ASnapshotIsACopy) {
  const FlyScenario sc = standard();
  Flight f = make_flight(sc, test::aero());
  test::fly_ticks(sc, f, 600);
  const State snapshot = f.state;
  test::fly_ticks(sc, f, 600);
  const std::uint64_t straight_on = state_hash(f.state);
  f.state = snapshot;  // roll back and replay
  test::fly_ticks(sc, f, 600);
  EXPECT_EQ(state_hash(f.state), straight_on);
}

TEST(Step, RejectsInvalidInputsAndKeepsFlying) {
  const FlyScenario sc = standard();
  Flight f = make_flight(sc, test::aero());
  test::fly_ticks(sc, f, 240);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3 hand = f.state.fliers[0].hand;
  for (const FlierInput& bad :
       {FlierInput{Vec3(nan, 0, 1), 0.0}, FlierInput{Vec3(0, 0, 1), nan}, FlierInput{Vec3(1e9, 0, 1), 0.0},
        FlierInput{Vec3(0, 0, -5), 0.0}, FlierInput{Vec3(0, 0, 1), 100.0}}) {
    Inputs in;
    in.fliers.push_back(bad);
    const StepReport r = step(f.model, f.state, in, f.workspace);
    EXPECT_EQ(r.rejected_inputs, 1);
    EXPECT_TRUE(r.ok());
    EXPECT_EQ(f.state.fliers[0].hand, hand);  // held where it was
  }
  EXPECT_LT(test::fly_ticks(sc, f, 240), 0.01);
}

// A flier thrown out of the world (finite, 1e29 m away: a crafted keyframe's tail flung its
// line there within a substep) touches nothing and is put back as the tick started: FCL's
// penetration search (libccd's MPR) on a 1e29 m capsule against a kite never ended before.
TEST(Step, AFlierThrownOutOfTheWorldTouchesNothingAndIsPutBack) {
  Match m = make_match(test::short_match("pocket", {"fighter", "flier"}, 4.0), test::aero());
  for (int k = 0; k < 120; ++k) step(m.model, m.state, Inputs{}, m.workspace);
  ChainState& line = m.state.fliers[0].line;
  for (std::size_t j = 6; j < line.x.size(); ++j) line.x[j] = Vec3(4.9e29, 8.4e28, 2.9e27) * (1.0 + 0.01 * j);
  const FlierState thrown = m.state.fliers[0];
  const StepReport r = step(m.model, m.state, Inputs{}, m.workspace);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].find("flier 0: state is not finite or left the world"), std::string::npos) << r.errors[0];
  expect_same_bits(m.state.fliers[0].line, thrown.line, "line");
  EXPECT_EQ(m.state.fliers[0].kite.x, thrown.kite.x);
  // The other flier flies on.
  EXPECT_TRUE(detail::flier_in_world(m.state.fliers[1], m.model.world_limit_m));
  EXPECT_GT(m.state.fliers[1].kite.x.z(), 2.0);
}

TEST(Step, ReelingChangesTheLineWhileItFlies) {
  FlyScenario sc = standard();
  sc.reel_m_s = 2.0;  // let out 2 m/s
  Flight f = make_flight(sc, test::aero());
  test::fly_ticks(sc, f, test::seconds_to_ticks(f, 5.0));
  const ChainState& line = f.state.fliers[0].line;
  EXPECT_NEAR(line.length_m(), 40.0, 0.05);
  EXPECT_EQ(line.segments(), 40);  // split at the nominal 1 m
  // Material coordinates: 0 at the kite, the paid-out length at the hand, increasing.
  EXPECT_DOUBLE_EQ(line.material_m.back(), 0.0);
  EXPECT_NEAR(line.material_m.front(), 40.0, 0.05);
  for (std::size_t j = 1; j < line.material_m.size(); ++j) EXPECT_GT(line.material_m[j - 1], line.material_m[j]);
  // Reel in again.
  sc.reel_m_s = -3.0;
  double worst = 0;
  for (int i = 0; i < 600; ++i) {
    const StepReport r = step(f.model, f.state, fly_inputs(sc, f, f.state.tick), f.workspace);
    ASSERT_TRUE(r.ok());
    worst = std::max(worst, r.max_line_strain);
  }
  EXPECT_NEAR(f.state.fliers[0].line.length_m(), 25.0, 0.05);
  EXPECT_LT(worst, 0.01);
}

// The report's strain is the line's as the tick leaves it (step.cpp takes it from the last
// projection where nothing has moved the line since): checked against max_strain of the state
// after every tick of a kite that falls in still air and lies on the ground (the ground's own
// projection), of a launch in a gale (ticks run again), of a line reeled out and in, and at eight
// substeps, where the predictor leaves the line within the tolerance and the projection still
// takes a step (tension_predictor.cpp).
TEST(Step, TheReportedStrainIsTheLinesAsTheTickLeavesIt) {
  struct Case {
    const char* what;
    double wind_m_s, reel_m_s;
    int ticks, substeps;
  };
  for (const Case& c :
       {Case{"still air", 0.0, 0.0, 1200, 1}, Case{"gale", 20.0, 0.0, 240, 1}, Case{"reel out", 6.0, 2.0, 600, 1},
        Case{"reel in", 6.0, -2.0, 600, 1}, Case{"eight substeps", 6.0, 0.0, 600, 8}}) {
    FlyScenario sc = standard();
    sc.wind_m_s = c.wind_m_s;
    sc.reel_m_s = c.reel_m_s;
    sc.substeps = c.substeps;
    Flight f = make_flight(sc, test::aero());
    int refined = 0;
    for (int k = 0; k < c.ticks; ++k) {
      const StepReport r = step(f.model, f.state, fly_inputs(sc, f, f.state.tick), f.workspace);
      ASSERT_TRUE(r.ok()) << c.what;
      refined += r.refined_ticks;
      ASSERT_EQ(r.max_line_strain, max_strain(f.state.fliers[0].line)) << c.what << ", tick " << k;
    }
    if (c.wind_m_s == 20.0) {
      EXPECT_GT(refined, 0) << "the gale's launch should run a tick again";
    }
  }
}

}  // namespace
}  // namespace kenka
