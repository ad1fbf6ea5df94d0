// Mass properties and the rectangles of section 3.6, against closed forms: a rectangular
// lamina b x c of mass m has I = m c^2 / 12 about its spanwise axis and m b^2 / 12 about its
// vertical axis; a thin rod of mass m and length l has m l^2 / 12 about its middle
// (perpendicular axis theorem gives I_zz = I_xx + I_yy for a plane body).
#include "kenka/kite_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/fixture.hpp"

namespace kenka {
namespace {

TEST(KiteModel, LaminaAndRodInertiaMatchClosedForms) {
  KiteDesign d = parse_kite_design(
      "name t\noutline -0.4 0  0.4 0  0.4 1.2  -0.4 1.2\nsail_density 0.1\nbridle 0 0.75 0.1\n"
      "spar spine 0 0 0 1.2 0.01 0.005 13e9 600\n",
      "t.kite");
  const KiteModel m = build_kite_model(d);
  const double sail = 0.1 * 0.96, rod = 600 * 0.01 * 0.005 * 1.2;
  EXPECT_NEAR(m.mass_kg, sail + rod, 1e-12);
  EXPECT_NEAR(m.cg_design.y(), 0.6, 1e-12);
  EXPECT_NEAR(m.cg_design.x(), 0.0, 1e-12);
  EXPECT_NEAR(m.inertia_body(0, 0), sail * 1.44 / 12 + rod * 1.44 / 12, 1e-12);
  EXPECT_NEAR(m.inertia_body(1, 1), sail * 0.64 / 12, 1e-12);
  EXPECT_NEAR(m.inertia_body(2, 2), m.inertia_body(0, 0) + m.inertia_body(1, 1), 1e-12);
  EXPECT_NEAR(m.inertia_body(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(m.aspect_ratio_pitch, 0.8 * 0.8 / 0.96, 1e-12);  // b / c for a rectangle
  EXPECT_NEAR(m.bridle_body.y(), 0.15, 1e-12);
  EXPECT_NEAR(m.bridle_body.z(), -0.1, 1e-12);
}

double strip_area(const KiteModel& m) {
  double a = 0;
  for (const auto& s : m.pitch_strips) a += s.width_m * (s.y_top_m - s.y_bottom_m);
  return a;
}

TEST(KiteModel, TheRectangleIsOneRectangle) {
  const KiteModel m = build_kite_model(test::design("rectangle"));
  ASSERT_EQ(m.pitch_strips.size(), 1u);
  ASSERT_EQ(m.roll_strips.size(), 1u);
  EXPECT_NEAR(m.pitch_strips[0].width_m, 0.8, 1e-12);
  EXPECT_NEAR(m.pitch_strips[0].y_top_m - m.pitch_strips[0].y_bottom_m, 1.2, 1e-9);
  EXPECT_NEAR(m.roll_strips[0].x_right_m - m.roll_strips[0].x_left_m, 0.8, 1e-9);
}

TEST(KiteModel, TheDiamondIsFiveRectanglesEachReachingTheOutline) {
  const KiteModel m = build_kite_model(test::design("diamond"));
  ASSERT_EQ(m.pitch_strips.size(), 5u);
  EXPECT_NEAR(strip_area(m), m.area_m2, 1e-4 * m.area_m2);
  // Symmetric, tallest in the middle, and each strip spans the diamond from its lower to
  // its upper edge (mean over the strip) rather than a fixed height.
  const auto& s = m.pitch_strips;
  EXPECT_NEAR(s[0].y_top_m - s[0].y_bottom_m, s[4].y_top_m - s[4].y_bottom_m, 1e-9);
  EXPECT_GT(s[2].y_top_m - s[2].y_bottom_m, s[1].y_top_m - s[1].y_bottom_m);
  EXPECT_GT(s[1].y_top_m - s[1].y_bottom_m, s[0].y_top_m - s[0].y_bottom_m);
  // Outer strip of the 0.8 x 1.0 diamond: x in [0.24, 0.4]; the outline's height there falls
  // linearly from 0.4 to 0, its mean is 0.2.
  EXPECT_NEAR(s[4].y_top_m - s[4].y_bottom_m, 0.2, 1e-4);
  double roll_area = 0;
  for (const auto& r : m.roll_strips) roll_area += r.height_m * (r.x_right_m - r.x_left_m);
  EXPECT_NEAR(roll_area, m.area_m2, 1e-4 * m.area_m2);
}

TEST(KiteModel, TheYakkoIsTwoSleevesAndABody) {
  const KiteModel m = build_kite_model(test::design("yakko"));
  ASSERT_EQ(m.pitch_strips.size(), 3u);
  const auto& s = m.pitch_strips;
  EXPECT_NEAR(s[0].y_top_m - s[0].y_bottom_m, 0.5, 1e-9);  // sleeve
  EXPECT_NEAR(s[1].y_top_m - s[1].y_bottom_m, 1.0, 1e-9);  // body, foot to head
  EXPECT_NEAR(s[2].y_top_m - s[2].y_bottom_m, 0.5, 1e-9);
  EXPECT_NEAR(strip_area(m), 0.8, 1e-9);
  ASSERT_EQ(m.roll_strips.size(), 2u);
  EXPECT_NEAR(m.roll_strips[0].x_right_m - m.roll_strips[0].x_left_m, 0.4, 1e-9);  // body only
  EXPECT_NEAR(m.roll_strips[1].x_right_m - m.roll_strips[1].x_left_m, 1.2, 1e-9);  // sleeves
}

TEST(KiteModel, AnyOutlineDecomposes) {
  // A user's own design: an irregular pentagon, seven strips each way.
  const KiteDesign d = parse_kite_design(
      "name own\noutline 0 0  0.5 0.3  0.4 0.9  -0.1 1.1  -0.6 0.4\nsail_density 0.05\n"
      "bridle 0 0.6 0.15\nstrips 7 7\n",
      "own.kite");
  const KiteModel m = build_kite_model(d);
  EXPECT_EQ(m.pitch_strips.size(), 7u);
  EXPECT_EQ(m.roll_strips.size(), 7u);
  EXPECT_NEAR(strip_area(m), m.area_m2, 1e-3 * m.area_m2);
}

}  // namespace
}  // namespace kenka
