// Lines as inextensible mass-spring chains, against the catenary: a uniform heavy cable of
// length L hung between two points at the same height a span D apart takes the shape
// y = a cosh(x / a) with 2 a sinh(D / 2a) = L; its sag is a (cosh(D / 2a) - 1) and the
// tension at a support is w a cosh(D / 2a) for weight w per metre (e.g. Irvine, Cable
// Structures, 1981, ch. 1).
#include "kenka/chain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "step/stages.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

double catenary_parameter(double span, double length) {
  double lo = 1e-3 * span, hi = 1e3 * span;  // 2a sinh(D/2a) falls from huge to D as a grows
  for (int i = 0; i < 200; ++i) {
    const double a = 0.5 * (lo + hi);
    (2 * a * std::sinh(span / (2 * a)) > length ? lo : hi) = a;
  }
  return 0.5 * (lo + hi);
}

HangingFlight hang(double length, double span, int segments) {
  HangingLine spec;
  spec.length_m = length;
  spec.span_m = span;
  spec.segments = segments;
  return make_hanging_line(spec, test::design("rectangle"), test::aero());
}

TEST(Chain, HeavyLineHangsAsACatenary) {
  HangingFlight h = hang(12.0, 10.0, 48);
  const double strain = test::fly_ticks(h.scenario, h.flight, test::seconds_to_ticks(h.flight, 60.0));
  EXPECT_LT(strain, 0.01);
  const FlierState& s = h.flight.state.fliers[0];
  double lowest = 1e9;
  for (const auto& p : s.line.x) lowest = std::min(lowest, p.z());
  const double sag = s.hand.z() - lowest;
  const double a = catenary_parameter(10.0, 12.0);
  const double expected_sag = a * (std::cosh(5.0 / a) - 1.0);
  EXPECT_NEAR(sag, expected_sag, 0.02 * expected_sag) << "sag " << sag << " m, catenary " << expected_sag << " m";
  // Nearly still: a line in still air rings down slowly.
  double speed = 0;
  for (const auto& v : s.line.v) speed = std::max(speed, v.norm());
  EXPECT_LT(speed, 0.05);
  // Tension at the support: w a cosh(D / 2a).
  const double w = h.flight.model.fliers[0].line.mass_per_m * h.flight.model.env.gravity_m_s2;
  const double expected_tension = w * a * std::cosh(5.0 / a);
  EXPECT_NEAR(hand_tension_n(s), expected_tension, 0.03 * expected_tension);
}

TEST(Chain, StaysInextensibleWhenYanked) {
  // The hand jerks a nearly taut line 3 m sideways in 0.3 s (the ends stay closer than the
  // line is long, so the line can follow without stretching).
  HangingFlight h = hang(10.5, 10.0, 40);
  double worst = 0;
  for (int i = 0; i < 600; ++i) {
    Inputs in;
    const double t = i * h.flight.model.dt_s;
    in.fliers.push_back({Vec3(0.0, t < 0.3 ? 10.0 * t : 3.0, 10.0), 0.0});
    const StepReport r = step(h.flight.model, h.flight.state, in, h.flight.workspace);
    ASSERT_TRUE(r.ok());
    worst = std::max(worst, r.max_line_strain);
  }
  EXPECT_LT(worst, 0.01);
}

TEST(Chain, StraightChainHasItsLengthAndMaterialCoordinates) {
  const ChainState c = make_straight_chain(Vec3::Zero(), Vec3(3, 4, 0), 5.0, 10);
  EXPECT_EQ(c.segments(), 10);
  EXPECT_NEAR(c.length_m(), 5.0, 1e-12);
  EXPECT_NEAR(max_strain(c), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.material_m.front(), 5.0);
  EXPECT_DOUBLE_EQ(c.material_m.back(), 0.0);
}

// detail::segment_at (stages.hpp) finds by bisection what a walk from the hand finds: the first
// segment whose material span holds the coordinate, or segments() where none does. Uneven spans,
// as reeling leaves them, one of them of no length; probes on the nodes, between them, and past
// either end.
TEST(Chain, SegmentAtMaterialFindsWhatAWalkFromTheHandFinds) {
  ChainState c = make_straight_chain(Vec3(0, 0, 0), Vec3(0, 0, 10), 10.0, 7);
  c.material_m = {12.5, 11.0, 10.9, 7.0, 7.0, 3.25, 1.0, 0.2};
  auto walk = [](const ChainState& chain, double m) {
    int i = 0;
    while (i < chain.segments() && !(chain.material_m[i] >= m && m >= chain.material_m[i + 1])) ++i;
    return i;
  };
  const std::vector<double> probes = {13.0, 12.5, 12.0, 11.0, 10.95, 10.9, 8.0, 7.0,
                                      5.0,  3.25, 2.0,  1.0,  0.5,   0.2,  0.1, -1.0};
  for (double m : probes) EXPECT_EQ(detail::segment_at(c, m), walk(c, m)) << m;
  EXPECT_EQ(detail::segment_at(c, 7.0), 2);   // the first span that holds it
  EXPECT_EQ(detail::segment_at(c, 13.0), 7);  // on the reel: none
  EXPECT_EQ(detail::segment_at(c, 0.1), 7);   // past the kite: none
  ChainState bare = c;
  bare.x.resize(1);
  bare.material_m = {5.0};
  bare.rest_m.clear();
  ASSERT_EQ(bare.segments(), 0);
  EXPECT_EQ(detail::segment_at(bare, 5.0), 0);
}

}  // namespace
}  // namespace kenka
