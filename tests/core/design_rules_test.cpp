// What a hosted match allows of a kite (kenka/design_rules.hpp, issue #35): every shipped
// design, and what from-image and tune make, is within the limits; a design over each limit is
// refused with its figure. The mass is checked against the sail's and spars' own sum.
#include "kenka/design_rules.hpp"

#include <gtest/gtest.h>

#include "tests/fixture.hpp"

namespace kenka {
namespace {

TEST(DesignRules, EveryShippedDesignIsWithinTheLimits) {
  for (const char* name : {"rectangle", "diamond", "yakko", "rokkaku", "drawn-yakko", "drawn-star", "drawn-wanwan",
                           "drawn-yakko-tuned", "drawn-wanwan-tuned"})
    EXPECT_EQ(design_problem(test::design(name)), "") << name;
}

TEST(DesignRules, ADesignOverALimitIsRefusedWithItsFigure) {
  // Too large: the rectangle scaled to 3.6 m tall.
  KiteDesign big = test::design("rectangle");
  for (Vec2& p : big.outline) p *= 3.0;
  EXPECT_EQ(design_problem(big), "3.60 m tall; a match allows at most 3 m");
  // Too heavy: the rectangle's 0.96 m^2 sail at 1.2 kg/m^2 is 1.15 kg before its spars.
  KiteDesign heavy = test::design("rectangle");
  heavy.sail_density_kg_m2 = 1.2;
  EXPECT_EQ(design_problem(heavy).find("kg with its spars and tails; a match allows at most 1 kg"), 5u)
      << design_problem(heavy);
  // Tails count: 16 ribbons of 50 m, 5 cm wide, at 0.08 kg/m^2 are 3.2 kg.
  KiteDesign tails = test::design("rectangle");
  tails.tails.assign(16, TailSpec{Vec2(0.0, 0.0), 50.0, 20, 0.05, 0.08});
  EXPECT_NE(design_problem(tails).find("kg with its spars and tails"), std::string::npos);
  // Too detailed: a 100-point outline (a circle).
  KiteDesign round = test::design("rectangle");
  round.outline.clear();
  for (int i = 0; i < 100; ++i)
    round.outline.emplace_back(0.5 * std::cos(0.0628 * i), 0.6 + 0.5 * std::sin(0.0628 * i));
  EXPECT_EQ(design_problem(round), "an outline of 100 points; a match allows at most 64");
  // The limits are the caller's to set.
  DesignLimits loose;
  loose.max_size_m = 4.0;
  loose.max_mass_kg = 2.0;  // the big rectangle's sail alone is 9 x 0.96 m^2 x 0.11 kg/m^2 = 0.95 kg
  EXPECT_EQ(design_problem(big, loose), "");
}

}  // namespace
}  // namespace kenka
