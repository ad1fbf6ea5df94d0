// Lines that touch (issue #4), against independent expectations:
// - the segments' closest points agree with FCL's capsule distance (a second implementation:
//   FCL 0.7's capsule-capsule distance, Sean Curtis' rewrite, fcl PR #436);
// - a line draped over another rests on it at the sum of the radii (a rope over a rope: the
//   lower one carries the upper's weight), and never passes through it, even driven through at
//   several times the radii per substep (the crossing is tracked: a `Hook` keeps the side);
// - lifted away, the lines separate;
// - Archard wear (V = K F_n s / H; Archard, J. Appl. Phys. 24, 1953), on a line held across a
//   kite's line and pressed into it (SawingLines): between equal lines the one held still wears
//   at one spot and is cut, the one let out through the contact spreads its wear along what
//   passed (kite fighters' "let line out through the cut", shared/notes/physics-notes.md); a
//   harder press (a larger normal force, measured from the held line's statics) cuts sooner; a
//   glass-coated line cuts a plain one, and a plain one does not cut it.
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "kenka/rng.hpp"
#include "kenka/segment_distance.hpp"
#include "tests/fixture.hpp"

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
    const SegmentPair mine = closest_points(a0, a1, b0, b1);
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
  int refined = 0;  // ticks run again with finer substeps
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
      const auto p = closest_points(a.x[i], a.x[i + 1], b.x[j], b.x[j + 1]);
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
    const StepReport rep = step(r.f.model, r.f.state, r.hold(off), r.f.workspace);
    r.refined += rep.refined_ticks > 0 ? 1 : 0;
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
  // Resting on it: b above a, at the sum of the radii, not floating and not through. The
  // contact projection puts the lines there exactly, less what the last projection of the
  // lines' lengths moves them (measured: 1.5 nm short of 3 mm). Allowed: 1 % of the sum (30 um),
  // the accuracy the tests ask of the lines' lengths (test::kMaxLineStrain); a contact distance
  // off by a few per cent fails (x1.4 rests at 4.2 mm).
  EXPECT_GT(gap, 0.0);
  EXPECT_NEAR(gap, r_sum, test::kMaxLineStrain * r_sum) << "gap " << gap << " m";
  EXPECT_EQ(r.f.state.contacts.hooks.size(), 1u) << "one crossing, one hook";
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
  // The contacts' stretch from stopping b is taken back by more rounds of projection and
  // contacts within the substep, not by running ticks again with finer substeps (6 of these
  // 528 ticks were; 49 without the rounds).
  EXPECT_LE(r.refined, 12);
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

TEST(LineContacts, ANonFiniteLineIsReportedNotHandedToFcl) {
  // A line with a NaN node (what a blown-up projection leaves) must not reach FCL's tree
  // build, which recursed without end on it; the step reports the flier and goes on, and the
  // other flier still steps.
  CrossedLines spec;
  Rig r = rig(spec);
  run(r, 0.5);
  r.f.state.fliers[1].line.x[spec.segments / 2].z() = std::numeric_limits<double>::quiet_NaN();
  const Vec3 a_before = r.f.state.fliers[0].line.x[spec.segments / 2];
  const StepReport rep = step(r.f.model, r.f.state, r.hold(Vec3::Zero()), r.f.workspace);
  ASSERT_FALSE(rep.ok());
  EXPECT_NE(rep.errors.front().find("flier 1"), std::string::npos) << rep.errors.front();
  EXPECT_TRUE(r.f.state.fliers[0].line.x[spec.segments / 2].allFinite());
  EXPECT_NE(r.f.state.fliers[0].line.x[spec.segments / 2], a_before) << "flier 0 did not step";
}

// The rectangle flying on 30 m in 6 m/s for 15 s, contacts on: a line to wear through.
Flight flying_for_a_cut(const FlyScenario& sc) {
  Flight f = make_flight(sc, test::aero());
  f.model.contacts.enabled = true;
  test::fly_ticks(sc, f, test::seconds_to_ticks(f, 15.0));
  return f;
}
// The wear that leaves 0.1 % of the line's cross-section in one bin.
double wear_through_m3(const Flight& f) {
  const double d = f.model.fliers[0].line.width_m;
  return 0.999 * kPi * d * d / 4.0 * f.model.contacts.wear_bin_m;
}

TEST(LineContacts, AWornStretchBreaksAndTheFreedKiteLandsDownwind) {
  // A kite flying on 30 m in 6 m/s, its line worn through halfway (as a fight would leave it):
  // the line breaks there, the kite keeps the upper half with a free end and comes down
  // downwind of the flier; the hand keeps the lower half, slack.
  FlyScenario sc;
  sc.design = test::design("rectangle");
  sc.seconds = 40.0;
  Flight f = flying_for_a_cut(sc);
  FlierState& s = f.state.fliers[0];
  const auto spot = static_cast<std::int64_t>(15.0 / f.model.contacts.wear_bin_m);  // 15 m from the kite
  s.wear.put({spot, wear_through_m3(f), 1});
  const Vec3 hand = s.hand;
  StepReport r = step(f.model, f.state, fly_inputs(sc, f, f.state.tick), f.workspace);
  StepReport r2 = step(f.model, f.state, fly_inputs(sc, f, f.state.tick), f.workspace);
  StepReport r3 = step(f.model, f.state, fly_inputs(sc, f, f.state.tick), f.workspace);
  bool cut = false;
  for (const StepReport* rep : {&r, &r2, &r3}) {
    for (const MatchEvent& e : rep->events) cut = cut || (e.kind == EventKind::Cut && e.player == 0 && e.other == 1);
  }
  ASSERT_TRUE(cut) << "tension " << s.line.tension_n[15];
  ASSERT_TRUE(s.line_cut);
  EXPECT_NEAR(s.line.length_m(), 15.0, 0.6);
  EXPECT_NEAR(s.remnant.length_m(), 15.0, 0.6);
  for (int k = 0; k < static_cast<int>(60.0 / f.model.dt_s); ++k) {
    const StepReport rep = step(f.model, f.state, fly_inputs(sc, f, f.state.tick), f.workspace);
    ASSERT_TRUE(rep.ok());
  }
  // The free end moves: it is not held.
  EXPECT_GT((s.line.x.front() - hand).norm(), 5.0);
  EXPECT_LT(s.kite.x.z(), 1.0);                 // down
  EXPECT_GT(s.kite.x.x(), hand.x() + 20.0);     // downwind (the wind blows along +x)
  EXPECT_LT(s.remnant.tension_n.front(), 1.0);  // the hand's line is slack
}

TEST(LineContacts, ACutNextToANodeLeavesNoStubSegment) {
  // Worn through a fraction of a millimetre from a node, the split leaves no segment much
  // shorter than the others: a 1 mm stub at the remnant's free end held 20-40 % strain for
  // the projection (in a match of remote bots, the ticks were refined up to 64 substeps while
  // it lasted).
  // Both pieces keep the line's length between them.
  FlyScenario sc;
  sc.design = test::design("rectangle");
  const Flight f = flying_for_a_cut(sc);
  const FlierState& s = f.state.fliers[0];
  const double bin = f.model.contacts.wear_bin_m;
  const int node = s.line.segments() / 2;
  const double segment_m = s.line.rest_m[node];
  const double length_m = s.line.length_m();
  for (const double side : {-1.0, 1.0}) {
    Flight g = f;
    FlierState& t = g.state.fliers[0];
    // The bin whose centre lies within a bin of the node, on this side.
    const auto spot = static_cast<std::int64_t>(std::floor(t.line.material_m[node] / bin + 0.5 * side));
    t.wear.put({spot, wear_through_m3(g), 1});
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(step(g.model, g.state, fly_inputs(sc, g, g.state.tick), g.workspace).ok());
    ASSERT_TRUE(t.line_cut);
    EXPECT_NEAR(t.line.length_m() + t.remnant.length_m(), length_m, 1e-9);
    for (const ChainState* c : {&t.line, &t.remnant}) {
      for (double r : c->rest_m) EXPECT_GE(r, 0.5 * segment_m) << "side " << side;
    }
    // The pieces' recoil may call for finer substeps once; the stub did every few ticks.
    int refined = 0;
    for (std::uint64_t k = 0; k < test::seconds_to_ticks(g, 1.0); ++k) {
      const StepReport rep = step(g.model, g.state, fly_inputs(sc, g, g.state.tick), g.workspace);
      ASSERT_TRUE(rep.ok());
      refined += rep.refined_ticks > 0 ? 1 : 0;
      EXPECT_LT(max_strain(t.remnant), test::kMaxLineStrain) << "side " << side << " tick " << k;
    }
    EXPECT_LE(refined, 1) << "side " << side;
  }
}

// The sawing rig (scenario.hpp): a held across b's flying line, pressed into it.
struct Saw {
  Flight f;
  Vec3 hand_a, hand_b;
  std::uint64_t cut_tick_a = 0, cut_tick_b = 0;  // 0: not cut
  double start_s = 0.0;
};
Saw saw_rig(const SawingLines& spec) {
  Saw r;
  r.f = make_sawing_lines(spec, test::design("rectangle"), test::aero());
  r.hand_a = r.f.state.fliers[0].hand;
  r.hand_b = r.f.state.fliers[1].hand;
  r.start_s = r.f.state.tick * r.f.model.dt_s;
  return r;
}
// b's hand reels at `reel_m_s` and moves by `stroke(t)` along b's line toward the kite; a is held.
void run_saw(Saw& r, double seconds, double reel_m_s, const std::function<double(double)>& stroke = {}) {
  const Vec3 along = (r.f.state.fliers[1].line.x[1] - r.f.state.fliers[1].line.x[0]).normalized();
  const auto ticks = static_cast<int>(std::lround(seconds / r.f.model.dt_s));
  for (int k = 0; k < ticks; ++k) {
    const double t = (r.f.state.tick + 1) * r.f.model.dt_s - r.start_s;
    Inputs in;
    in.fliers.push_back({r.hand_a, 0.0});
    in.fliers.push_back({r.hand_b + (stroke ? stroke(t) : 0.0) * along, reel_m_s});
    const StepReport rep = step(r.f.model, r.f.state, in, r.f.workspace);
    ASSERT_TRUE(rep.ok()) << rep.errors.front();
    ASSERT_LT(rep.max_line_strain, test::kMaxLineStrain) << "at " << t << " s";
    for (const MatchEvent& e : rep.events) {
      if (e.kind != EventKind::Cut) continue;
      (e.player == 0 ? r.cut_tick_a : r.cut_tick_b) = r.f.state.tick;
    }
  }
}
// The most of one bin of a flier's line worn away, as a fraction of the line's section.
double worn_fraction(const Flight& f, int flier) {
  const FlierModel& fm = f.model.fliers[flier];
  const double bin_volume = kPi * 0.25 * fm.line.width_m * fm.line.width_m * f.model.contacts.wear_bin_m;
  double most = 0.0;
  for (const WearSpot& w : f.state.fliers[flier].wear) most = std::max(most, w.worn_m3 / bin_volume);
  return most;
}
double worn_volume(const Flight& f, int flier) {
  double v = 0.0;
  for (const WearSpot& w : f.state.fliers[flier].wear) v += w.worn_m3;
  return v;
}
// How long a stretch of a flier's line carries wear of at least `fraction` of the most worn bin.
double worn_length_m(const Flight& f, int flier, double fraction) {
  const WearRecord& wear = f.state.fliers[flier].wear;
  double most = 0.0;
  for (const WearSpot& w : wear) most = std::max(most, w.worn_m3);
  if (most <= 0.0) return 0.0;
  std::int64_t lo = INT64_MAX, hi = INT64_MIN;
  for (const WearSpot& w : wear) {
    if (w.worn_m3 < fraction * most) continue;
    lo = std::min(lo, w.bin);
    hi = std::max(hi, w.bin);
  }
  return (hi - lo + 1) * f.model.contacts.wear_bin_m;
}
// The normal force b presses on a with, from a's statics: a carries nothing but its weight, the
// wind on it and b's push, so b's push is what balances the pulls of a's two held ends.
double normal_force_on_a(const Flight& f) {
  const ChainState& a = f.state.fliers[0].line;
  const int n = a.segments();
  const Vec3 pull_hand = a.tension_n[0] * (a.x[0] - a.x[1]).normalized();
  const Vec3 pull_kite = a.tension_n[n - 1] * (a.x[n] - a.x[n - 1]).normalized();
  const double weight_n = f.model.fliers[0].line.mass_per_m * a.length_m() * f.model.env.gravity_m_s2;
  return (pull_hand + pull_kite - Vec3(0.0, 0.0, weight_n)).norm();
}

TEST(Wear, BetweenEqualLinesTheOneLetOutThroughTheContactOutlastsTheOneHeldStill) {
  // Both lines glass-coated. a is held still: it wears at one spot, b's width. b is let out at
  // 0.5 m/s: its wear is spread along all the line that passed the contact. Kite fighters let
  // line out while sawing for this reason (shared/notes/physics-notes.md, "Cutting").
  SawingLines spec;
  Saw r = saw_rig(spec);
  ASSERT_GT(normal_force_on_a(r.f), 1.0) << "the press does not load the contact";
  run_saw(r, 6.0, 0.5);
  ASSERT_GT(r.cut_tick_a, 0u) << "a held still was not cut; worn " << worn_fraction(r.f, 0);
  EXPECT_EQ(r.cut_tick_b, 0u);
  EXPECT_LT(worn_fraction(r.f, 1), 0.1) << "b's wear should be spread out";
  EXPECT_LT(worn_length_m(r.f, 0, 0.1), 0.01) << "a's wear is at one spot";
  EXPECT_GT(worn_length_m(r.f, 1, 0.1), 0.2) << "b's wear is along the line let out";
}

TEST(Wear, AHarderPressCutsSooner) {
  // Archard (J. Appl. Phys. 24, 1953): V = K F_n s / H, so at the same sawing a larger normal
  // force cuts sooner. Plain a held still, glass b's hand sawing +-0.2 m at 1 Hz along its line;
  // a pressed 0.5 m and 1.5 m into b's line. The normal force is measured from a's statics.
  // A harder press also pulls a tighter, and a tighter line breaks with less wear; so the worn
  // volume itself is compared too, after 0.3 s of the same sawing, before either is cut.
  auto cut_after = [](double press_m, double& force_n, double& worn_early_m3) {
    SawingLines spec;
    spec.press_m = press_m;
    spec.abrasiveness_a = 0.0;
    Saw r = saw_rig(spec);
    force_n = normal_force_on_a(r.f);
    const auto saw = [](double t) { return 0.2 * std::sin(2.0 * kPi * t); };
    run_saw(r, 0.3, 0.0, saw);
    EXPECT_EQ(r.cut_tick_a, 0u) << "pressed " << press_m << " m: cut within 0.3 s";
    worn_early_m3 = worn_volume(r.f, 0);
    run_saw(r, 19.7, 0.0, saw);
    EXPECT_GT(r.cut_tick_a, 0u) << "pressed " << press_m << " m: not cut; worn " << worn_fraction(r.f, 0);
    return r.cut_tick_a * r.f.model.dt_s - r.start_s;
  };
  double f_light = 0.0, f_hard = 0.0, worn_light = 0.0, worn_hard = 0.0;
  const double light_s = cut_after(0.5, f_light, worn_light);
  const double hard_s = cut_after(1.5, f_hard, worn_hard);
  ASSERT_GT(f_hard, 1.5 * f_light) << "the harder press should press harder";
  EXPECT_GT(worn_hard, 1.5 * worn_light) << "worn after 0.3 s: " << worn_light << " and " << worn_hard << " m3";
  EXPECT_LT(hard_s, light_s) << "F_n " << f_light << " and " << f_hard << " N, cut after " << light_s << " and "
                             << hard_s << " s";
}

TEST(Wear, TheCoatedLineCutsThePlainOneFirst) {
  // The same rig, b's hand sawing +-0.2 m along its line, a held still (the line that loses
  // between equal lines, above). Plain a against glass-coated b is cut within seconds; coated a
  // against plain b is not cut in five times that,
  // and plain b is the one that wears (K from the other line's coating: glass grit is a two-body
  // abrasive, 1e-3 to 1e-1, against polymer-on-polymer adhesive wear, 1e-6 to 1e-4; Hutchings
  // & Shipway, "Tribology", 2017, ch. 5-6).
  SawingLines plain_a;
  plain_a.abrasiveness_a = 0.0;
  plain_a.abrasiveness_b = 1.0;
  const auto saw = [](double t) { return 0.2 * std::sin(2.0 * kPi * t); };  // +-0.2 m at 1 Hz
  Saw r = saw_rig(plain_a);
  run_saw(r, 6.0, 0.0, saw);
  ASSERT_GT(r.cut_tick_a, 0u) << "plain a was not cut by glass b";
  EXPECT_EQ(r.cut_tick_b, 0u);
  const double cut_after_s = r.cut_tick_a * r.f.model.dt_s - r.start_s;

  SawingLines coated_a;
  coated_a.abrasiveness_a = 1.0;
  coated_a.abrasiveness_b = 0.0;
  Saw q = saw_rig(coated_a);
  run_saw(q, 5.0 * cut_after_s, 0.0, saw);
  EXPECT_GT(normal_force_on_a(q.f), 1.0) << "the lines parted";
  EXPECT_EQ(q.cut_tick_a, 0u) << "coated a was cut by plain b";
  EXPECT_LT(worn_fraction(q.f, 0), 0.01);
  EXPECT_GT(worn_volume(q.f, 1), 100.0 * worn_volume(q.f, 0));
}

// A second flier whose kite is held at `centre` with attitude q, its line hanging slack from
// the bridle to a hand 1.5 m along `hand_dir`: a kite to touch, in any world.
void add_held_kite(Flight& f, const Vec3& centre, const Quat& q, const Vec3& hand_dir) {
  HangingLine spec;
  spec.length_m = 1.6;
  spec.span_m = 1.5;
  spec.segments = 8;
  Flight g = make_hanging_line(spec, test::design("rectangle"), test::aero()).flight;
  FlierState k = g.state.fliers[0];
  k.kite.q = q;
  k.kite.x = centre;
  const Vec3 bridle = bridle_world(g.model.fliers[0], k.kite);
  k.hand = bridle + 1.5 * hand_dir.normalized();
  for (int j = 0; j <= spec.segments; ++j) k.line.x[j] = k.hand + (bridle - k.hand) * (double(j) / spec.segments);
  f.model.fliers.push_back(g.model.fliers[0]);
  f.state.fliers.push_back(k);
}

TEST(KiteContacts, ALineRestsOnAHeldKite) {
  // A held kite pushes like a wall: a line hung across a kite held flat 0.3 m under its chord
  // (its free sag is about 0.6 m) lies on the sail, its middle at the box's top plus the line's
  // radius, not through it.
  HangingLine spec;
  spec.length_m = 10.1;
  spec.span_m = 10.0;
  spec.segments = 40;
  Flight f = make_hanging_line(spec, test::design("rectangle"), test::aero()).flight;
  const Vec3 centre = f.state.fliers[0].hand + Vec3(5.0, 0.0, -0.3);
  add_held_kite(f, centre, Quat::Identity(), Vec3(0.0, -1.0, -1.0));
  f.model.contacts.enabled = true;
  Inputs in;
  for (const FlierState& fs : f.state.fliers) in.fliers.push_back({fs.hand, 0.0});
  int kite_contacts = 0;
  for (int k = 0; k < static_cast<int>(4.0 / f.model.dt_s); ++k) {
    const StepReport rep = step(f.model, f.state, in, f.workspace);
    ASSERT_TRUE(rep.ok()) << rep.errors.front();
    kite_contacts += rep.kite_contacts;
  }
  EXPECT_GT(kite_contacts, 0);
  const ChainState& a = f.state.fliers[0].line;
  const double top = centre.z() + 0.5 * f.model.contacts.kite_thickness_m + 0.5 * f.model.fliers[0].line.width_m;
  const double mid_z = a.x[spec.segments / 2].z();
  EXPECT_GT(mid_z, top - 0.005) << "the line went into the kite";
  EXPECT_LT(mid_z, top + 0.02) << "the line does not rest on the kite";
}

// A free kite laid on a held kite tilted by `tilt_deg`, its line slack from a hand kept above it
// (no wind): how far down the slope it has slid after `seconds`.
double slide_on_incline(double tilt_deg, double friction, double seconds) {
  HangingLine spec;  // the held kite's flier: a short line hung beside it
  spec.length_m = 1.6;
  spec.span_m = 1.5;
  spec.segments = 8;
  Flight f = make_hanging_line(spec, test::design("rectangle"), test::aero()).flight;
  FlierState& held = f.state.fliers[0];
  const Quat q0(Eigen::AngleAxisd(tilt_deg / kDegPerRad, Vec3::UnitX()));
  const Vec3 centre(0.0, 0.0, 5.0);
  held.kite.q = q0;
  held.kite.x = centre;
  const Vec3 bridle0 = bridle_world(f.model.fliers[0], held.kite);
  held.hand = bridle0 + Vec3(0.0, 0.0, -1.5);
  for (int j = 0; j <= spec.segments; ++j) {
    held.line.x[j] = held.hand + (bridle0 - held.hand) * (double(j) / spec.segments);
  }
  // The free kite face down on it (its bridle up, away from the held one), just touching.
  const Vec3 normal = q0 * Vec3::UnitZ();
  const Quat q1 = q0 * Quat(Eigen::AngleAxisd(kPi, Vec3::UnitY()));
  add_held_kite(f, centre + (f.model.contacts.kite_thickness_m + 0.001) * normal, q1, Vec3::UnitZ());
  f.model.fliers[1].kite_held = false;
  f.model.contacts.enabled = true;
  f.model.contacts.kite_friction = friction;
  const Vec3 held_hand = f.state.fliers[0].hand;  // add_held_kite moved the fliers: no references
  const Vec3 start = f.state.fliers[1].kite.x;
  const Vec3 down_slope = (q0 * Vec3::UnitY()).dot(Vec3::UnitZ()) > 0.0 ? -(q0 * Vec3::UnitY()) : q0 * Vec3::UnitY();
  for (int k = 0; k < static_cast<int>(seconds / f.model.dt_s); ++k) {
    Inputs in;
    in.fliers.push_back({held_hand, 0.0});
    in.fliers.push_back({bridle_world(f.model.fliers[1], f.state.fliers[1].kite) + Vec3(0.0, 0.0, 1.45), 0.0});
    const StepReport rep = step(f.model, f.state, in, f.workspace);
    EXPECT_TRUE(rep.ok()) << rep.errors.front();
    if (!rep.ok()) break;
  }
  return (f.state.fliers[1].kite.x - start).dot(down_slope);
}

TEST(KiteContacts, AKiteOnATiltedKiteHoldsOrSlidesAsCoulombSays) {
  // A block on an incline: it stays while tan(theta) < mu, else slides at g (sin theta - mu cos
  // theta). With mu 0.3: at 10 deg (tan 0.18) the kite stays; at 25 deg (tan 0.47) it slides
  // 0.5 a t^2 within 25 %; without friction at 10 deg it slides.
  const double g = 9.80665, t = 0.4;
  EXPECT_LT(std::abs(slide_on_incline(10.0, 0.3, 1.0)), 0.01);
  const double th = 25.0 / kDegPerRad;
  const double expected = 0.5 * g * (std::sin(th) - 0.3 * std::cos(th)) * t * t;
  EXPECT_NEAR(slide_on_incline(25.0, 0.3, t), expected, 0.25 * expected);
  EXPECT_GT(slide_on_incline(10.0, 0.0, t), 0.5 * 0.5 * g * std::sin(10.0 / kDegPerRad) * t * t);
}

}  // namespace
}  // namespace kenka
