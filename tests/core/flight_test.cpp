// Kite flight against independent checks:
// - a quasi-static solution (moment balance about the bridle for alpha, then the force balance
//   for the line angle), computed here from the tables and the kite's geometry alone;
// - the paper's own observations: without yaw damping the kite does not settle (3.3), pulling
//   the line by walking backwards makes it fly higher (5);
// - a kite in still air falls and lies on the ground; a gale and a jerking hand break nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "kenka/rng.hpp"
#include "kenka/spar_bending.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

struct QuasiStatic {
  double alpha_deg, elevation_deg, tension_n;
};

// Equilibrium of a kite held on a massless straight line in uniform wind U along +x, in the
// x-z plane. The sail makes angle alpha with the wind, nose upwind and up. For a single pitch
// strip (the rectangle): drag C_D q S along the wind, lift C_L q S straight up, acting at the
// centre of pressure r(alpha) c below the leading edge; the weight at the centre of mass. The
// line holds the kite at the bridle, so the moment about the bridle vanishes; the line lies
// along the resultant, which gives its angle and the tension.
QuasiStatic solve_quasi_static(const KiteModel& km, const AeroTable& aero, double U, double rho, double g) {
  const auto& strip = km.pitch_strips.at(0);
  const double c = strip.y_top_m - strip.y_bottom_m;
  double span_ratio = 1.0;
  QuasiStatic out{};
  for (int outer = 0; outer < 20; ++outer) {  // spar bending depends on the tension
    const double area = strip.width_m * span_ratio * c;
    auto moment = [&](double alpha_deg, double* fx, double* fz) {
      const double a = alpha_deg / kDegPerRad;
      const double ey_x = -std::cos(a), ey_z = std::sin(a);  // body y (toward the nose)
      const double ez_x = std::sin(a), ez_z = std::cos(a);   // body z (toward the back)
      const double q = 0.5 * rho * U * U * area;
      const double drag = q * aero.drag(alpha_deg, km.aspect_ratio_pitch);
      const double lift = q * aero.lift(alpha_deg, km.aspect_ratio_pitch);
      const double y_cp = strip.y_top_m - aero.cp_fraction(alpha_deg) * c;
      // Positions relative to the bridle, in world x-z.
      const Vec3& b = km.bridle_body;
      const double bx = b.y() * ey_x + b.z() * ez_x, bz = b.y() * ey_z + b.z() * ez_z;
      const double px = y_cp * ey_x - bx, pz = y_cp * ey_z - bz;  // centre of pressure
      const double gx = -bx;  // centre of mass (only its x matters for a vertical force)
      if (fx) *fx = drag;
      if (fz) *fz = lift - km.mass_kg * g;
      // Moment about +y of the world (r x F)_y = r_z F_x - r_x F_z.
      return (pz * drag - px * lift) - (gx * -km.mass_kg * g);
    };
    double lo = 5.0, hi = 85.0;
    const double m_lo = moment(lo, nullptr, nullptr);
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (lo + hi);
      ((moment(mid, nullptr, nullptr) > 0) == (m_lo > 0) ? lo : hi) = mid;
    }
    double fx, fz;
    out.alpha_deg = 0.5 * (lo + hi);
    moment(out.alpha_deg, &fx, &fz);
    out.elevation_deg = std::atan2(fz, fx) * kDegPerRad;
    out.tension_n = std::hypot(fx, fz);
    span_ratio = km.bow_spars.empty() ? 1.0 : bend_spar(km.bow_spars[0].beam, out.tension_n).projected_ratio;
  }
  return out;
}

FlyScenario light_short_line(const std::string& kite, double wind) {
  FlyScenario sc;
  sc.design = test::design(kite);
  sc.design.tails.clear();
  sc.wind_m_s = wind;
  sc.line_m = 10.0;
  sc.segments = 10;
  sc.line_diameter_m = 0.3e-3;  // 0.07 g/m: light
  return sc;
}

TEST(Flight, SteadyFlightMatchesTheQuasiStaticSolution) {
  for (double wind : {4.0, 6.0, 9.0}) {
    const FlyScenario sc = light_short_line("rectangle", wind);
    Flight f = make_flight(sc, test::aero());
    EXPECT_LT(test::fly_ticks(sc, f, test::seconds_to_ticks(f, 40.0)), 0.01);
    const FlierModel& fm = f.model.fliers[0];
    const FlierState& s = f.state.fliers[0];
    const QuasiStatic qs =
        solve_quasi_static(fm.kite, test::aero(), wind, f.model.env.air_density_kg_m3, f.model.env.gravity_m_s2);
    // The line's angle: hand to bridle (the kite's centre of mass sits off the line).
    const Vec3 d = bridle_world(fm, s.kite) - s.hand;
    const double line_elev = std::atan2(d.z(), std::hypot(d.x(), d.y())) * kDegPerRad;
    // The solution has a massless straight line and a kite at rest; the flight, after 40 s, a
    // light line with its own weight and drag. They differ by at most 0.07 deg, 0.71 % and
    // 0.125 deg over the three winds (the last two at 9 m/s). Allowed: about twice that. A kite
    // drag 6 % too large moves the line 1.8 to 1.9 deg lower and pulls 1.5 to 3.2 % harder.
    EXPECT_NEAR(line_elev, qs.elevation_deg, 0.15) << "wind " << wind;
    EXPECT_NEAR(hand_tension_n(s), qs.tension_n, 0.015 * qs.tension_n) << "wind " << wind;
    EXPECT_NEAR(s.kite.angle_of_attack_deg, qs.alpha_deg, 0.25) << "wind " << wind;
  }
}

// Amplitude of the kite's rotation rate about its normal and of its sideways travel over
// the window [from, to) seconds of a flight.
struct Swing {
  double max_yaw_rate, max_side_m;
  bool fell;
};

Swing swing_of(double yaw_damping) {
  FlyScenario sc;
  sc.design = test::design("rectangle");
  sc.design.yaw_damping = yaw_damping;
  sc.seed = 7;  // a tilted launch
  Flight f = make_flight(sc, test::aero());
  test::fly_ticks(sc, f, test::seconds_to_ticks(f, 20.0));
  Swing out{0, 0, false};
  for (int i = 0; i < 1200; ++i) {  // the next 10 s
    test::fly_ticks(sc, f, 1);
    const auto& k = f.state.fliers[0].kite;
    out.max_yaw_rate = std::max(out.max_yaw_rate, std::abs(k.w_body.z()));
    out.max_side_m = std::max(out.max_side_m, std::abs(k.x.y()));
    out.fell = out.fell || k.x.z() < 2.0;
  }
  return out;
}

TEST(Flight, YawDampingStopsTheSwing) {
  // Paper, 3.3: without the restoring moment of the bent spars the kite kept swinging from
  // side to side; yaw damping in its place let it settle.
  const Swing undamped = swing_of(0.0);
  const Swing damped = swing_of(0.5);
  EXPECT_TRUE(undamped.fell || undamped.max_side_m > 3.0 || undamped.max_yaw_rate > 0.5)
      << "undamped: side " << undamped.max_side_m << " m, yaw rate " << undamped.max_yaw_rate;
  EXPECT_FALSE(damped.fell);
  EXPECT_LT(damped.max_side_m, 0.5);
  EXPECT_LT(damped.max_yaw_rate, 0.05);
}

TEST(Flight, WalkingBackwardsFliesHigher) {
  // Paper, 5: pulling the line strongly makes the kite fly higher, as with a real kite. In a
  // light wind, where it matters most.
  FlyScenario still;
  still.design = test::design("rectangle");
  still.wind_m_s = 3.0;
  FlyScenario walk = still;
  walk.walk_m_s = 2.0;
  walk.walk_after_s = 20.0;
  Flight a = make_flight(still, test::aero());
  Flight b = make_flight(walk, test::aero());
  const auto ticks = test::seconds_to_ticks(a, 30.0);
  test::fly_ticks(still, a, ticks);
  test::fly_ticks(walk, b, ticks);
  const double e_still = elevation_deg(a.state.fliers[0]);
  const double e_walk = elevation_deg(b.state.fliers[0]);
  EXPECT_GT(e_walk, e_still + 4.0) << "still " << e_still << " deg, walking " << e_walk << " deg";
  EXPECT_GT(b.state.fliers[0].kite.x.z(), a.state.fliers[0].kite.x.z() + 1.0);
  EXPECT_GT(hand_tension_n(b.state.fliers[0]), hand_tension_n(a.state.fliers[0]));
}

TEST(Flight, TheFourShapesSettleAtDifferentEquilibria) {
  std::vector<FlightSummary> results;
  for (const char* name : {"rectangle", "diamond", "yakko", "rokkaku"}) {
    FlyScenario sc;
    sc.design = test::design(name);
    sc.wind_m_s = 6.0;
    sc.seconds = 40.0;
    Flight f = make_flight(sc, test::aero());
    const FlightSummary s = run_flight(sc, f);
    EXPECT_TRUE(s.errors.empty());
    EXPECT_TRUE(s.settled) << name << ": rate " << s.max_rate_last_2s;
    EXPECT_FALSE(s.down) << name << ": " << s.down_why;
    EXPECT_GT(s.height_m, 10.0) << name;
    EXPECT_LT(s.max_strain, 0.01) << name;
    results.push_back(s);
  }
  for (std::size_t i = 0; i < results.size(); ++i) {
    for (std::size_t j = i + 1; j < results.size(); ++j) {
      const double de = std::abs(results[i].elevation_deg - results[j].elevation_deg);
      const double da = std::abs(results[i].angle_of_attack_deg - results[j].angle_of_attack_deg);
      EXPECT_TRUE(de > 0.5 || da > 0.5) << i << " vs " << j;
    }
  }
}

TEST(Flight, WithoutWindTheKiteFallsAndLiesOnTheGround) {
  FlyScenario sc;
  sc.design = test::design("rectangle");
  sc.wind_m_s = 0.0;
  Flight f = make_flight(sc, test::aero());
  test::fly_ticks(sc, f, test::seconds_to_ticks(f, 30.0));
  const FlierState& s = f.state.fliers[0];
  const FlierModel& fm = f.model.fliers[0];
  // Lying on the ground: no higher than its stiff bridle can prop it, not through it, still.
  EXPECT_LT(s.kite.x.z(), fm.kite.bridle_body.norm());
  EXPECT_LT(s.kite.v.norm(), 0.01);
  EXPECT_LT(s.kite.w_body.norm(), 0.01);
  double lowest = 1e9;
  for (const auto& v : fm.kite.outline_body) lowest = std::min(lowest, (s.kite.x + s.kite.q * v).z());
  EXPECT_NEAR(lowest, 0.0, 2e-3);
  for (const auto& p : s.line.x) EXPECT_GE(p.z(), -2e-3);
  for (const auto& t : s.tails)
    for (const auto& p : t.x) EXPECT_GE(p.z(), -1e-6);
}

// Issue #35: a kite that lies still on the grass is down, not settled. Without wind the
// rectangle falls and its sail rests on the ground; a star with its bridle knot low and close
// (0.2 m up a 1.2 m star, 5 cm out) never gets up: it comes to rest on the ground.
TEST(Flight, AKiteOnTheGroundIsDownNotSettled) {
  FlyScenario calm;
  calm.design = test::design("rectangle");
  calm.wind_m_s = 0.0;
  calm.seconds = 40.0;  // the line's drag lets it down slowly: still falling at 20 s
  Flight f = make_flight(calm, test::aero());
  const FlightSummary lying = run_flight(calm, f);
  EXPECT_TRUE(lying.down);
  EXPECT_EQ(lying.down_why, "the sail rests on the ground");
  EXPECT_FALSE(lying.settled) << "still, but on the ground";
  EXPECT_LT(lying.max_rate_last_2s, 0.05) << "it is still: only being down keeps it from settled";

  FlyScenario star;
  star.design = parse_kite_design(
      "name star\n"
      "outline 0.0 1.2  -0.1469 0.8023  -0.5706 0.7854  -0.2378 0.5227  -0.3527 0.1146  0.0 0.35  0.3527 0.1146"
      "  0.2378 0.5227  0.5706 0.7854  0.1469 0.8023\n"
      "sail_density 0.04\n"
      "spar spine 0 0.125 0 1.190 0.008 0.005 13e9 670\n"
      "spar cross -0.5706 0.7854 0.5706 0.7854 0.008 0.005 13e9 670 bows\n"
      "bridle 0 0.2 0.05\n"
      "yaw_damping 0.5\n",
      "star.kite");
  star.seconds = 30.0;
  star.seed = 1;  // `kenka fly`'s default launch tilt (with none, this star rises on its own)
  Flight g = make_flight(star, test::aero());
  const FlightSummary s = run_flight(star, g);
  EXPECT_TRUE(s.down) << "height " << s.height_m;
  EXPECT_LT(s.max_height_last_5s_m, 2.0);
  EXPECT_EQ(s.down_why, "the sail rests on the ground");
  EXPECT_FALSE(s.settled);
  // And the shipped kites that fly are not down (TheFourShapesSettleAtDifferentEquilibria).
}

TEST(Flight, AGaleAndAJerkingHandBreakNothing) {
  for (const char* name : {"rectangle", "rokkaku"}) {
    FlyScenario sc;
    sc.design = test::design(name);
    sc.wind_m_s = 25.0;
    Flight f = make_flight(sc, test::aero());
    Rng rng(42);
    double worst = 0;
    Vec3 hand = f.state.fliers[0].hand;
    for (int i = 0; i < 120 * 20; ++i) {
      if (i % 30 == 0) hand = Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0.5, 2.5));
      Inputs in;
      in.fliers.push_back({hand, rng.uniform(-1, 1)});
      const StepReport r = step(f.model, f.state, in, f.workspace);
      ASSERT_TRUE(r.ok()) << r.errors.front();
      worst = std::max(worst, r.max_line_strain);
    }
    EXPECT_LT(worst, 0.01) << name;
    const auto& k = f.state.fliers[0].kite;
    EXPECT_TRUE(k.x.allFinite() && k.v.allFinite() && k.w_body.allFinite());
  }
}

TEST(Flight, StrongerWindBowsTheSparsAndShrinksTheSail) {
  // Section 3.5: the line's pull bends the cross spar; its ends draw in, S = S_init l'/l.
  double last_ratio = 1.0, last_bow = 0.0;
  for (double wind : {3.0, 6.0, 10.0}) {
    FlyScenario sc;
    sc.design = test::design("rectangle");
    sc.wind_m_s = wind;
    Flight f = make_flight(sc, test::aero());
    test::fly_ticks(sc, f, test::seconds_to_ticks(f, 20.0));
    const auto& k = f.state.fliers[0].kite;
    const std::vector<BentSpar> bent = bent_spars(f.model.fliers[0], k);
    ASSERT_EQ(bent.size(), 1u);  // the rectangle's upper cross spar
    EXPECT_LT(k.span_ratio, last_ratio) << "wind " << wind;
    EXPECT_GT(bent[0].mid_deflection_m, last_bow) << "wind " << wind;
    EXPECT_NEAR(k.spar_load_n, hand_tension_n(f.state.fliers[0]), 0.1 * k.spar_load_n);
    last_ratio = k.span_ratio;
    last_bow = bent[0].mid_deflection_m;
  }
}

TEST(Flight, SteadyFlightDoesNotDependOnTheSubstep) {
  // The projection moves each body through the matrix its implicit step used (M + h D); with
  // M alone the implicit drag would resist the correction and the equilibrium would shift
  // with h. What is left is the stepping's first-order error: against 32 substeps, measured
  // elevation +0.065 / +0.016 deg, angle of attack -0.089 / -0.043 deg, tension -0.34 /
  // -0.13 % at 1 (the default) / 2 substeps.
  const auto fly = [](int substeps) {
    FlyScenario sc;
    sc.design = test::design("rectangle");
    sc.substeps = substeps;
    Flight f = make_flight(sc, test::aero());
    const FlightSummary s = run_flight(sc, f);
    EXPECT_TRUE(s.settled) << substeps << " substeps";
    return s;
  };
  const FlightSummary fine = fly(32);
  struct Bound {
    int substeps;
    double elevation_deg, alpha_deg, tension;
  };
  for (const Bound& b : {Bound{1, 0.1, 0.15, 0.005}, Bound{2, 0.05, 0.1, 0.005}}) {
    const FlightSummary s = fly(b.substeps);
    EXPECT_NEAR(s.elevation_deg, fine.elevation_deg, b.elevation_deg) << b.substeps << " substeps";
    EXPECT_NEAR(s.angle_of_attack_deg, fine.angle_of_attack_deg, b.alpha_deg) << b.substeps << " substeps";
    EXPECT_NEAR(s.hand_tension_n, fine.hand_tension_n, b.tension * fine.hand_tension_n) << b.substeps << " substeps";
  }
}

TEST(Flight, AnyUserDesignFliesWithoutBreaking) {
  // Random star-shaped outlines with a spine, a bowed cross spar and sometimes a tail: whatever
  // a user draws, the simulation stays finite and the line within its strain bound.
  Rng rng(2026);
  for (int k = 0; k < 12; ++k) {
    const int corners = 3 + static_cast<int>(rng.uniform() * 7);
    std::string text = "name random\noutline";
    double top = 0, bottom = 1e9, left = 1e9, right = -1e9;
    std::vector<Vec2> pts;
    for (int i = 0; i < corners; ++i) {
      const double a = 2 * kPi * (i + rng.uniform(0.1, 0.9)) / corners;
      const double r = rng.uniform(0.3, 0.8);
      pts.emplace_back(r * std::cos(a), 1.0 + r * std::sin(a));
    }
    for (const auto& p : pts) {
      text += " " + std::to_string(p.x()) + " " + std::to_string(p.y());
      top = std::max(top, p.y()), bottom = std::min(bottom, p.y());
      left = std::min(left, p.x()), right = std::max(right, p.x());
    }
    const double h = top - bottom, cross = bottom + 0.8 * h;
    text += "\nsail_density " + std::to_string(rng.uniform(0.03, 0.12));
    text += "\nspar spine 0 " + std::to_string(bottom + 0.01) + " 0 " + std::to_string(top - 0.01) +
            " 0.008 0.005 13e9 670";
    text += "\nspar cross " + std::to_string(left) + " " + std::to_string(cross) + " " + std::to_string(right) + " " +
            std::to_string(cross) + " 0.010 0.007 13e9 670 bows";
    text += "\nbridle 0 " + std::to_string(bottom + rng.uniform(0.5, 0.75) * h) + " " +
            std::to_string(rng.uniform(0.0, 0.3));
    if (rng.uniform() < 0.5) text += "\ntail 0 " + std::to_string(bottom + 0.01) + " 1.5 15 0.04 0.08";
    text += "\nstrips " + std::to_string(1 + k % 5) + " " + std::to_string(1 + (k / 2) % 5);
    text += "\nyaw_damping 0.5\n";
    FlyScenario sc;
    sc.design = parse_kite_design(text, "random.kite");
    sc.seed = 1 + k;
    Flight f = make_flight(sc, test::aero());
    SCOPED_TRACE(text);
    test::fly_ticks(sc, f, test::seconds_to_ticks(f, 15.0));
    const auto& kite = f.state.fliers[0].kite;
    EXPECT_TRUE(kite.x.allFinite() && kite.q.coeffs().allFinite());
    EXPECT_GE(kite.x.z(), -0.5);
  }
}

}  // namespace
}  // namespace kenka
