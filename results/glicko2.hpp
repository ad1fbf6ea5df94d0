// Ratings by Glicko-2 (issue #36): Mark E. Glickman, "Example of the Glicko-2 system" (Boston
// University, 2013), the system's steps 1-8 with the Illinois algorithm for the volatility
// (step 5.1-5.5). A match of several kites is one rating period of games between every pair
// of its players, each scored by their places: the better place wins, the same place draws.
#pragma once

#include <string>
#include <vector>

namespace kenka::results {

struct Rating {
  double rating = 1500.0;  // Glickman's defaults for an unrated player
  double deviation = 350.0;
  double volatility = 0.06;
};

struct Game {
  Rating opponent;     // as it was before the period
  double score = 0.0;  // 1 a win, 0.5 a draw, 0 a loss
};

struct Glicko2Settings {
  double tau = 0.5;              // the system constant: how fast volatility changes (0.3 to 1.2)
  double epsilon = 0.000001;     // step 5's convergence tolerance
  double max_deviation = 350.0;  // a long-idle player's deviation grows no further
};

// The player's rating after one rating period of `games` (none: only the deviation grows).
Rating rate(const Rating& before, const std::vector<Game>& games, const Glicko2Settings& s = {});

// A match's players by their places (1 the best; equal places tie), each with the rating
// it had: everyone's rating after it, in the same order, all from the ratings before.
std::vector<Rating> rate_match(const std::vector<Rating>& before, const std::vector<int>& places,
                               const Glicko2Settings& s = {});

}  // namespace kenka::results
