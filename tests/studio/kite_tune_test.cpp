// Tuning by simulation (studio/kite_tune.hpp, issue #35): the shipped designs with their bridle
// knots moved where no kite maker would tie them do not fly; the tune brings each back to
// flight, judged by a flight of its own (`run_flight`, as `kenka fly` judges).
#include "studio/kite_tune.hpp"

#include <gtest/gtest.h>

#include "kenka/scenario.hpp"
#include "tests/fixture.hpp"

namespace kenka::studio {
namespace {

FlightSummary fly(const KiteDesign& d, double wind) {
  FlyScenario sc;
  sc.design = d;
  sc.wind_m_s = wind;
  sc.seed = 1;
  Flight f = make_flight(sc, test::aero());
  return run_flight(sc, f);
}

// The knot 0.2 of the way up the sail and 1 % of its height out: the sail lies flat into the
// wind and the kite never climbs (a bad knot, as kite makers know: too low and too close).
KiteDesign badly_bridled(const std::string& name) {
  KiteDesign d = test::design(name);
  double lo = 1e9, hi = -1e9;
  for (const Vec2& p : d.outline) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
  d.bridle = Vec2(d.bridle.x(), lo + 0.2 * (hi - lo));
  d.bridle_depth_m = 0.01 * (hi - lo);
  return d;
}

class TuneShipped : public ::testing::TestWithParam<const char*> {};

TEST_P(TuneShipped, BringsABadlyBridledDesignBackToFlight) {
  const KiteDesign bad = badly_bridled(GetParam());
  const FlightSummary before = fly(bad, 6.0);
  ASSERT_FALSE(before.settled) << GetParam() << " flies with its knot there: no test of the tune";
  TuneOptions opt;
  opt.wind_lo_m_s = 5.0;
  opt.wind_hi_m_s = 7.0;
  opt.tune_tails = false;  // the designs' own tails; the bridle alone must do it
  opt.winds = 3;
  opt.threads = 2;
  const TuneResult r = tune_kite(bad, test::aero(), opt);
  EXPECT_TRUE(r.flies);
  EXPECT_GE(r.best.settles, 2) << "of the three winds";
  EXPECT_LT(r.original.settles, r.best.settles);
  // An independent flight of the tuned design, longer than the tune's, at the middle wind.
  const FlightSummary after = fly(r.design, 6.0);
  EXPECT_TRUE(after.settled) << GetParam() << ": rate " << after.max_rate_last_2s << ", down " << after.down;
  EXPECT_GT(after.elevation_deg, 30.0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(ShippedDesigns, TuneShipped, ::testing::Values("rectangle", "diamond", "yakko", "rokkaku"));

TEST(Tune, TheSameResultWhateverTheThreads) {
  TuneOptions opt;
  opt.wind_lo_m_s = opt.wind_hi_m_s = 6.0;
  opt.tune_tails = false;
  opt.seconds = 10.0;
  opt.threads = 1;
  const KiteDesign bad = badly_bridled("diamond");
  const TuneResult one = tune_kite(bad, test::aero(), opt);
  opt.threads = 3;
  const TuneResult three = tune_kite(bad, test::aero(), opt);
  EXPECT_EQ(one.best.bridle_y, three.best.bridle_y);
  EXPECT_EQ(one.best.bridle_depth, three.best.bridle_depth);
  EXPECT_EQ(one.best.score, three.best.score);
  EXPECT_EQ(one.flights, three.flights);
}

TEST(Tune, TheTunedTextReplacesTheBridleAndTailsAndKeepsTheRest) {
  const std::string text =
      "# mine\nname t\noutline -0.4 0  0.4 0  0.4 1.2  -0.4 1.2\nsail_density 0.1\nbridle 0 0.3 0.01\n"
      "tail 0 0 1 10 0.04 0.08\ntexture t.png\n";
  KiteDesign d = parse_kite_design(text, "t.kite");
  Candidate c;
  c.bridle_y = 0.65, c.bridle_depth = 0.1, c.tails = 0;
  d.bridle = Vec2(0.0, 0.78);
  d.bridle_depth_m = 0.12;
  d.tails.clear();
  const std::string out = tuned_text(text, d, c, "t-tuned");
  const KiteDesign back = parse_kite_design(out, "t.kite");
  EXPECT_DOUBLE_EQ(back.bridle.y(), 0.78);
  EXPECT_DOUBLE_EQ(back.bridle_depth_m, 0.12);
  EXPECT_TRUE(back.tails.empty());
  EXPECT_EQ(back.texture, "t.png");
  EXPECT_EQ(back.name, "t-tuned");
  EXPECT_NE(out.find("# mine\n"), std::string::npos);
  EXPECT_NE(out.find("# tuned by `kenka kite tune`"), std::string::npos);
}

TEST(Tune, ABadRangeIsRefused) {
  TuneOptions opt;
  opt.wind_lo_m_s = 8.0;
  opt.wind_hi_m_s = 4.0;
  EXPECT_THROW(tune_kite(test::design("rectangle"), test::aero(), opt), std::invalid_argument);
  opt.wind_lo_m_s = 0.0;
  EXPECT_THROW(tune_kite(test::design("rectangle"), test::aero(), opt), std::invalid_argument);
}

}  // namespace
}  // namespace kenka::studio
