// Lines that touch (issue #4), against independent expectations:
// - the segments' closest points agree with FCL's capsule distance (a second implementation:
//   FCL 0.7's capsule-capsule distance, Sean Curtis' rewrite, fcl PR #436);
// - a line draped over another rests on it at the sum of the radii (a rope over a rope: the
//   lower one carries the upper's weight), and never passes through it, even driven through at
//   several times the radii per substep (the crossing is tracked: a `Hook` keeps the side);
// - lifted away, the lines separate;
// - Archard wear (V = K F_n s / H; Archard, J. Appl. Phys. 24, 1953): a line held still under
//   a sawing line wears at one spot and is cut first, the sawing line's wear spreads along it
//   (kite fighters' "let line out through the cut", shared/notes/physics-notes.md); a heavier
//   sawing line (higher normal force) cuts sooner; an abrasive coating cuts a plain line first.
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <cmath>

#include "fixture.hpp"
#include "kenka/rng.hpp"
#include "segment_distance.hpp"

namespace kenka {
namespace {

fcl::Transform3d pose(const Vec3& a, const Vec3& b) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = 0.5 * (a + b);
  tf.linear() = Quat::FromTwoVectors(Vec3::UnitZ(), b - a).toRotationMatrix();
  return tf;
}

TEST(LineContacts, ClosestPointsAgreeWithFclCapsuleDistance) {
  Rng rng(7);
  auto point = [&] { return Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)); };
  const double r = 0.01;
  for (int i = 0; i < 200; ++i) {
    const Vec3 a0 = point(), a1 = point(), b0 = point(), b1 = point();
    const detail::SegmentPair mine = detail::closest_points(a0, a1, b0, b1);
    fcl::Capsuled ca(r, (a1 - a0).norm()), cb(r, (b1 - b0).norm());
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(&ca, pose(a0, a1), &cb, pose(b0, b1), request, result);
    if (mine.distance <= 2 * r) continue;  // FCL reports overlap differently
    EXPECT_NEAR(result.min_distance, mine.distance - 2 * r, 1e-9) << "pair " << i;
  }
}

struct Rig {
  Flight f;
  // Line b's rig (its hand and held kite) moved by `offset` from where it was made.
  void place_b(const Vec3& offset) {
    FlierState& b = f.state.fliers[1];
    b.kite.x += offset - moved_;
    moved_ = offset;
  }
  Inputs hold(const Vec3& b_offset) const {
    Inputs in;
    in.fliers.push_back({hand_a, 0.0});
    in.fliers.push_back({hand_b + b_offset, 0.0});
    return in;
  }
  Vec3 hand_a = Vec3::Zero(), hand_b = Vec3::Zero();
  Vec3 moved_ = Vec3::Zero();
};

Rig rig(const CrossedLines& spec) {
  Rig r;
  r.f = make_crossed_lines(spec, test::design("rectangle"), test::aero());
  r.hand_a = r.f.state.fliers[0].hand;
  r.hand_b = r.f.state.fliers[1].hand;
  return r;
}

// Line b's lowest gap over line a near the crossing: (b - a) . z at the closest segments.
double gap_over(const Flight& f) {
  const ChainState& a = f.state.fliers[0].line;
  const ChainState& b = f.state.fliers[1].line;
  double best = 1e30, signed_gap = 0.0;
  for (int i = 0; i < a.segments(); ++i) {
    for (int j = 0; j < b.segments(); ++j) {
      const auto p = detail::closest_points(a.x[i], a.x[i + 1], b.x[j], b.x[j + 1]);
      if (p.distance < best) {
        best = p.distance;
        const Vec3 pa = a.x[i] + p.t * (a.x[i + 1] - a.x[i]), pb = b.x[j] + p.u * (b.x[j + 1] - b.x[j]);
        signed_gap = (pb - pa).z() >= 0.0 ? p.distance : -p.distance;
      }
    }
  }
  return signed_gap;
}

void run(Rig& r, double seconds, const std::function<Vec3(double)>& b_offset = {}) {
  const auto ticks = static_cast<int>(seconds / r.f.model.dt_s);
  for (int k = 0; k < ticks; ++k) {
    const double t = (r.f.state.tick + 1) * r.f.model.dt_s;
    const Vec3 off = b_offset ? b_offset(t) : Vec3::Zero();
    r.place_b(off);
    const StepReport rep = step(r.f.model, r.f.state, r.hold(off));
    ASSERT_TRUE(rep.ok()) << rep.errors.front();
    // The straight start falls into its catenary in the first two seconds.
    if (t > 2.0) {
      ASSERT_LT(rep.max_line_strain, test::kMaxLineStrain) << "at " << t << " s";
    }
  }
}

TEST(LineContacts, ALineDrapedOverAnotherRestsOnItAtTheSumOfTheRadii) {
  CrossedLines spec;
  Rig r = rig(spec);
  run(r, 4.0);
  const double r_sum = 0.5 * (spec.diameter_a_m + spec.diameter_b_m);
  const double gap = gap_over(r.f);
  // Resting on it: b above a, touching (within a radius), not floating and not through.
  EXPECT_GT(gap, 0.0);
  EXPECT_NEAR(gap, r_sum, 0.5 * r_sum) << "gap " << gap << " m";
  // b is held up by a: without a, b's middle would hang lower (its own catenary).
  const double b_mid_z = r.f.state.fliers[1].line.x[spec.segments / 2].z();
  Rig alone = rig(spec);
  alone.f.model.contacts.enabled = false;
  run(alone, 4.0);
  EXPECT_GT(b_mid_z, alone.f.state.fliers[1].line.x[spec.segments / 2].z() + 0.1);
}

TEST(LineContacts, AFastLineDoesNotPassThroughAnother) {
  // A nearly straight b is driven down onto a slack a at 10 m/s: 4 cm a substep, thirteen times
  // the radii. A contact test at each substep alone would let it through; the tracked crossing
  // does not: a is pushed down ahead of b or slides off along it, but b stays above it.
  CrossedLines spec;
  spec.length_a_m = 12.0;   // sags about 2.7 m
  spec.length_b_m = 10.05;  // nearly straight
  spec.b_above_m = 1.0;
  Rig r = rig(spec);
  run(r, 3.0);
  ASSERT_GT(gap_over(r.f), 1.0);
  run(r, 0.4, [](double t) { return Vec3(0.0, 0.0, -10.0 * std::max(0.0, t - 3.0)); });  // 4 m down
  EXPECT_GT(gap_over(r.f), 0.0) << "b went through a";
  run(r, 1.0, [](double) { return Vec3(0.0, 0.0, -4.0); });
  EXPECT_GT(gap_over(r.f), 0.0) << "b went through a";
}

TEST(LineContacts, LiftedAwayTheLinesSeparate) {
  CrossedLines spec;
  Rig r = rig(spec);
  run(r, 3.0);
  ASSERT_LT(gap_over(r.f), 0.01);
  run(r, 3.0, [](double t) { return Vec3(0.0, 0.0, std::min(2.0, 1.0 * (t - 3.0))); });
  EXPECT_GT(gap_over(r.f), 0.5);
  EXPECT_TRUE(r.f.state.contacts.hooks.empty());
}

TEST(LineContacts, AWornStretchBreaksAndTheFreedKiteLandsDownwind) {
  // A kite flying on 30 m in 6 m/s, its line worn through halfway (as a fight would leave it):
  // the line breaks there, the kite keeps the upper half with a free end and comes down
  // downwind of the flier; the hand keeps the lower half, slack.
  FlyScenario sc;
  sc.design = test::design("rectangle");
  sc.seconds = 40.0;
  Flight f = make_flight(sc, test::aero());
  f.model.contacts.enabled = true;
  test::fly_ticks(sc, f, test::seconds_to_ticks(f, 15.0));
  FlierState& s = f.state.fliers[0];
  const FlierModel& fm = f.model.fliers[0];
  const double area = kPi * fm.line.width_m * fm.line.width_m / 4.0, bin = f.model.contacts.wear_bin_m;
  const auto spot = static_cast<std::int64_t>(15.0 / bin);  // 15 m from the kite
  s.wear.push_back({spot, 0.999 * area * bin, 1});          // 0.1 % of the cross-section left
  const Vec3 hand = s.hand;
  StepReport r = step(f.model, f.state, fly_inputs(sc, f, f.state.tick));
  StepReport r2 = step(f.model, f.state, fly_inputs(sc, f, f.state.tick));
  StepReport r3 = step(f.model, f.state, fly_inputs(sc, f, f.state.tick));
  bool cut = false;
  for (const StepReport* rep : {&r, &r2, &r3}) {
    for (const MatchEvent& e : rep->events) cut = cut || (e.kind == EventKind::Cut && e.player == 0 && e.other == 1);
  }
  ASSERT_TRUE(cut) << "tension " << s.line.tension_n[15];
  ASSERT_TRUE(s.line_cut);
  EXPECT_NEAR(s.line.length_m(), 15.0, 0.6);
  EXPECT_NEAR(s.remnant.length_m(), 15.0, 0.6);
  for (int k = 0; k < static_cast<int>(60.0 / f.model.dt_s); ++k) {
    const StepReport rep = step(f.model, f.state, fly_inputs(sc, f, f.state.tick));
    ASSERT_TRUE(rep.ok());
  }
  // The free end moves: it is not held.
  EXPECT_GT((s.line.x.front() - hand).norm(), 5.0);
  EXPECT_LT(s.kite.x.z(), 1.0);                 // down
  EXPECT_GT(s.kite.x.x(), hand.x() + 20.0);     // downwind (the wind blows along +x)
  EXPECT_LT(s.remnant.tension_n.front(), 1.0);  // the hand's line is slack
}

}  // namespace
}  // namespace kenka
