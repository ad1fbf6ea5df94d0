// The aerodynamic table: its lookup against the measured curves it was transcribed from.
// Reference values: the kite paper's Figs. 3-5 as digitised in shared/data/kite-aero-tables
// (its README's "sanity facts": C_L of AR 0.68 peaks near 1.38 at ~39 deg, of AR 1.48 near
// 1.01 at ~21 deg; C_D at 45 deg is 1.19 and 0.80) and the paper's rules above 45 deg
// (section 3.2).
#include "kenka/aero_table.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "kenka/asset_error.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

// Found by the keyframe harness (issue #34, corpus/keyframe/regress-tail-stretched-3km): a NaN angle of
// attack was cast to a table index (undefined; UBSan's float-cast-overflow). It reads as the
// first row; the step reports the state that made it.
TEST(AeroTable, ANanAngleNeverBecomesAnIndex) {
  const AeroTable& t = test::aero();
  EXPECT_EQ(t.drag(std::nan(""), 4.0), t.drag(0.0, 4.0));
  EXPECT_EQ(t.cp_fraction(std::nan("")), t.cp_fraction(-1e9));
  EXPECT_TRUE(std::isnan(t.lift(std::nan(""), 4.0)));  // past 45 deg's branch: the NaN goes on
}

TEST(AeroTable, ReturnsTheTableAtItsPoints) {
  const AeroTable& t = test::aero();
  EXPECT_DOUBLE_EQ(t.lift(39.0, 0.68), 1.382978723);
  EXPECT_DOUBLE_EQ(t.lift(21.0, 1.48), 1.010638298);
  EXPECT_DOUBLE_EQ(t.drag(45.0, 0.68), 1.191489362);
  EXPECT_DOUBLE_EQ(t.drag(45.0, 1.48), 0.79787234);
  EXPECT_DOUBLE_EQ(t.lift(0.0, 0.68), 0.0);
  EXPECT_DOUBLE_EQ(t.drag(10.0, 1.48), 0.106382979);
}

TEST(AeroTable, EachAspectRatioReturnsItsOwnCurve) {
  // The 2008 reference code swapped the interpolation weights, so that AR 0.68 returned the
  // AR 1.48 curve; here each measured ratio gives its own curve.
  const AeroTable& t = test::aero();
  EXPECT_NEAR(t.lift(39.0, 0.68), 1.383, 1e-3);  // AR 0.68 peak
  EXPECT_NEAR(t.lift(39.0, 1.48), 0.840, 1e-3);
  EXPECT_NEAR(t.lift(21.0, 1.48), 1.011, 1e-3);  // AR 1.48 peak
  double best_alpha = 0, best = 0;
  for (int a = 0; a <= 45; ++a) {
    if (t.lift(a, 0.68) > best) best = t.lift(a, 0.68), best_alpha = a;
  }
  EXPECT_EQ(best_alpha, 39);
}

TEST(AeroTable, InterpolatesLinearlyInAlphaAndAspectRatio) {
  const AeroTable& t = test::aero();
  EXPECT_NEAR(t.lift(20.5, 0.68), 0.5 * (0.773049645 + 0.819148936), 1e-12);
  const double mid_ar = 0.5 * (0.68 + 1.48);
  EXPECT_NEAR(t.drag(45.0, mid_ar), 0.5 * (1.191489362 + 0.79787234), 1e-12);
}

TEST(AeroTable, ExtrapolatesInAspectRatioButNeverBelowZero) {
  const AeroTable& t = test::aero();
  // AR 2.28 lies one interval beyond 1.48: 2 * C(1.48) - C(0.68).
  EXPECT_NEAR(t.drag(45.0, 2.28), 2 * 0.79787234 - 1.191489362, 1e-12);
  for (double ar : {0.1, 3.0, 5.0, 10.0}) {
    for (int a = 0; a <= 90; ++a) {
      EXPECT_GE(t.lift(a, ar), 0.0) << "alpha " << a << " AR " << ar;
      EXPECT_GE(t.drag(a, ar), 0.0) << "alpha " << a << " AR " << ar;
    }
  }
}

TEST(AeroTable, Above45DegreesLiftFallsLinearlyToZeroAndDragHolds) {
  const AeroTable& t = test::aero();
  for (double ar : {0.68, 1.0, 1.48}) {
    const double cl45 = t.lift(45.0, ar), cd45 = t.drag(45.0, ar);
    EXPECT_NEAR(t.lift(90.0, ar), 0.0, 1e-15);
    EXPECT_NEAR(t.lift(67.5, ar), 0.5 * cl45, 1e-12);
    EXPECT_NEAR(t.lift(60.0, ar), cl45 * 30.0 / 45.0, 1e-12);
    EXPECT_DOUBLE_EQ(t.drag(60.0, ar), cd45);
    EXPECT_DOUBLE_EQ(t.drag(90.0, ar), cd45);  // not doubled, as the 2008 code's 1 - cos 2a did
  }
}

TEST(AeroTable, CentreOfPressureRunsFromTheQuarterChordToTheMiddle) {
  const AeroTable& t = test::aero();
  EXPECT_NEAR(t.cp_fraction(20.0), 0.28734, 1e-9);  // 0.010000 + 0.27734
  EXPECT_NEAR(t.cp_fraction(5.0), 0.28734, 1e-9);   // held below 20 deg
  EXPECT_NEAR(t.cp_fraction(90.0), 0.5, 1e-9);      // the plate's middle
  for (int a = 20; a < 90; ++a) EXPECT_LT(t.cp_fraction(a), t.cp_fraction(a + 1));
}

TEST(AeroTable, RejectsMalformedFilesWithTheLine) {
  EXPECT_THROW(AeroTable::parse("ar_low 0.68\nar_high 1.48\ncoef 0 0 0 0\n", "t.aero"), AssetError);
  try {
    AeroTable::parse("ar_low 0.68\nar_high 1.48\ncoef 1 0 0 0 0\n", "t.aero");
    FAIL();
  } catch (const AssetError& e) {
    EXPECT_STREQ(e.what(), "t.aero:3: coef rows must list alpha = 0, 1, ..., 45 deg in order; expected 0, got 1");
  }
  try {
    AeroTable::parse("ar_low x\n", "t.aero");
    FAIL();
  } catch (const AssetError& e) {
    EXPECT_STREQ(e.what(), "t.aero:1: ar_low 'x' is not a finite number");
  }
  EXPECT_THROW(AeroTable::parse("ar_low nan\n", "t.aero"), AssetError);
  EXPECT_THROW(AeroTable::load("/nonexistent.aero"), AssetError);
}

}  // namespace
}  // namespace kenka
