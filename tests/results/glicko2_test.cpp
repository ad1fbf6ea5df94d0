// Glicko-2 (results/glicko2.hpp) against the worked example of its author: Mark E. Glickman,
// "Example of the Glicko-2 system" (2013), section "Example calculation": a player rated 1500,
// RD 200, volatility 0.06, with tau 0.5, beats a 1400 (RD 30) and loses to a 1550 (RD 100) and a
// 1700 (RD 300), and comes out at 1464.06, RD 151.52, volatility 0.05999. And what holds of any
// rating: a match's places move winners up and losers down, by more the less certain a rating.
#include "results/glicko2.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kenka::results {
namespace {

TEST(Glicko2, GlickmansWorkedExample) {
  const Rating before{1500.0, 200.0, 0.06};
  const std::vector<Game> games = {
      {{1400.0, 30.0, 0.06}, 1.0}, {{1550.0, 100.0, 0.06}, 0.0}, {{1700.0, 300.0, 0.06}, 0.0}};
  const Rating after = rate(before, games);
  // The paper gives r' = 1464.06, RD' = 151.52 and sigma' = 0.05999 (cut, not rounded, at its
  // fifth decimal: this comes to 0.0599960).
  EXPECT_NEAR(after.rating, 1464.06, 0.01);
  EXPECT_NEAR(after.deviation, 151.52, 0.01);
  EXPECT_NEAR(after.volatility, 0.05999, 0.00001);
  EXPECT_LT(after.volatility, 0.06) << "three games much as expected: the volatility falls a little";
}

TEST(Glicko2, AnIdlePeriodOnlyWidensTheDeviation) {
  const Rating before{1620.0, 80.0, 0.06};
  const Rating after = rate(before, {});
  EXPECT_EQ(after.rating, before.rating);
  // Step 6: phi* = sqrt(phi^2 + sigma^2), on Glicko-2's scale (173.7178 to the point).
  EXPECT_NEAR(after.deviation, 173.7178 * std::sqrt(std::pow(80.0 / 173.7178, 2) + 0.06 * 0.06), 1e-9);
  EXPECT_EQ(rate(Rating{}, {}).deviation, 350.0) << "never wider than an unrated player's";
}

TEST(Glicko2, AMatchsPlacesRankItsPlayers) {
  // Four unrated players: the first place gains the most, the last loses as much (the games are
  // symmetric), and two who tie in the middle move together.
  const std::vector<Rating> before(4, Rating{});
  const std::vector<Rating> after = rate_match(before, {1, 2, 2, 4});
  EXPECT_GT(after[0].rating, after[1].rating);
  EXPECT_NEAR(after[1].rating, after[2].rating, 1e-9);
  EXPECT_GT(after[2].rating, after[3].rating);
  EXPECT_NEAR(after[0].rating - 1500.0, 1500.0 - after[3].rating, 1e-6);
  EXPECT_NEAR(after[1].rating, 1500.0, 1e-6) << "a tie in the middle, against a win and a loss, moves nothing";
  for (const Rating& r : after) EXPECT_LT(r.deviation, 350.0) << "playing narrows the deviation";
  // A settled rating moves less for the same win than an uncertain one.
  const std::vector<Rating> mixed = rate_match({Rating{1500, 50, 0.06}, Rating{1500, 350, 0.06}, Rating{}}, {1, 1, 3});
  EXPECT_LT(mixed[0].rating - 1500.0, mixed[1].rating - 1500.0);
  EXPECT_THROW(rate_match(before, {1, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace kenka::results
