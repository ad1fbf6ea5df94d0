// Which kites and chains go into a client's next snapshot, within its byte budget. Each kite and
// chain has a priority accumulator (Fiedler, "State Synchronization", gafferongames.com 2015):
// every snapshot adds the thing's weight to it; what must go goes first (the viewer's own kite;
// in the public stream every kite), then the others, the largest sum first, each that still
// fits; what went starts again from zero. Nothing waits forever: the longest-waiting always
// fits in a snapshot of the smallest budget the host accepts (min_budget_bytes). In a player's
// stream the others near its line weigh more (the relevance of Tribes' and Fiedler's models).
#pragma once

#include <cstddef>
#include <map>
#include <vector>

#include "protocol/snapshot_codec.hpp"

namespace kenka::net {

struct PlannerWeights {
  double kite = 1.0;     // another player's kite
  double line = 1.0;     // a line: what the fight is about
  double remnant = 0.5;  // what is left at a hand after a cut
  double tail = 0.25;    // tails only show how the kite flies
  // In a player's stream what is near its own line matters most (a line that may cut it): the
  // weights of another player's kite and chains are raised by up to `near_gain` times when the
  // two lines (hand to kite) come within a few `near_m` of each other; the player's own line
  // weighs as much as the nearest other.
  double near_gain = 3.0;
  double near_m = 10.0;
};

class SnapshotPlanner {
 public:
  // `viewer`: the player whose stream this is, or -1 for the public stream. The score goes when
  // it has changed since the last snapshot and every `score_every` snapshots.
  SnapshotPlanner(int viewer, int score_every, PlannerWeights weights = {});

  SnapshotPlan next(const State& state, std::size_t match_id_chars, std::size_t budget_bytes);

  // The smallest budget with which nothing waits forever: the part that must go and beside it
  // the largest chain (kMaxChainPoints nodes sent) or the score.
  static std::size_t min_budget_bytes(int players, int viewer, std::size_t match_id_chars);

 private:
  int viewer_, score_every_, since_score_ = 0;
  PlannerWeights w_;
  std::vector<double> kite_sum_;
  std::map<ChainRef, double> chain_sum_;
  std::vector<double> sent_score_;
};

}  // namespace kenka::net
