// Lines as inextensible mass-spring chains, against the catenary: a uniform heavy cable of
// length L hung between two points at the same height a span D apart takes the shape
// y = a cosh(x / a) with 2 a sinh(D / 2a) = L; its sag is a (cosh(D / 2a) - 1) and the
// tension at a support is w a cosh(D / 2a) for weight w per metre (e.g. Irvine, Cable
// Structures, 1981, ch. 1).
#include "kenka/chain.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fixture.hpp"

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

// A line of length L between the hand and a held kite's bridle, D apart, in still air.
struct Hanging {
  FlyScenario sc;
  Flight f;
  double span = 10.0;
};

Hanging hang(double length, double span, int segments) {
  Hanging h;
  h.span = span;
  h.sc.design = test::design("rectangle");
  h.sc.design.tails.clear();
  h.sc.wind_m_s = 0.0;
  h.sc.line_m = length;
  h.sc.segments = segments;
  h.sc.line_material = "polyester";
  h.sc.line_diameter_m = 3e-3;  // heavy: 9.8 g/m
  h.sc.hand_height_m = 10.0;
  h.sc.launch_elevation_deg = 0.0;
  h.f = make_flight(h.sc, test::aero());
  h.f.model.fliers[0].kite_held = true;
  FlierState& s = h.f.state.fliers[0];
  const Vec3 bridle = s.hand + Vec3(span, 0, 0);
  s.kite.x += bridle - bridle_world(h.f.model.fliers[0], s.kite);
  for (int j = 0; j <= segments; ++j) s.line.x[j] = s.hand + (bridle - s.hand) * (double(j) / segments);
  return h;
}

TEST(Chain, HeavyLineHangsAsACatenary) {
  Hanging h = hang(12.0, 10.0, 48);
  const double strain = test::fly_ticks(h.sc, h.f, test::seconds_to_ticks(h.f, 60.0));
  EXPECT_LT(strain, 0.01);
  const FlierState& s = h.f.state.fliers[0];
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
  const double w = h.f.model.fliers[0].line.mass_per_m * h.f.model.env.gravity_m_s2;
  const double expected_tension = w * a * std::cosh(5.0 / a);
  EXPECT_NEAR(hand_tension_n(s), expected_tension, 0.03 * expected_tension);
}

TEST(Chain, StaysInextensibleWhenYanked) {
  // The hand jerks a nearly taut line 3 m sideways in 0.3 s (the ends stay closer than the
  // line is long, so the line can follow without stretching).
  Hanging h = hang(10.5, 10.0, 40);
  h.sc.hand_height_m = 10.0;
  double worst = 0;
  for (int i = 0; i < 600; ++i) {
    Inputs in;
    const double t = i * h.f.model.dt_s;
    in.fliers.push_back({Vec3(0.0, t < 0.3 ? 10.0 * t : 3.0, 10.0), 0.0});
    const StepReport r = step(h.f.model, h.f.state, in);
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

}  // namespace
}  // namespace kenka
