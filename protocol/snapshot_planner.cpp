#include "protocol/snapshot_planner.hpp"

#include <algorithm>
#include <cmath>

#include "kenka/segment_distance.hpp"

namespace kenka::net {

SnapshotPlanner::SnapshotPlanner(int viewer, int score_every, PlannerWeights weights)
    : viewer_(viewer), score_every_(std::max(1, score_every)), w_(weights) {}

namespace {

int chain_nodes(const State& state, const ChainRef& r) {
  return static_cast<int>(chain_of(state, r).x.size());
}

// How much player i's things matter to `viewer`: 1 far away, up to 1 + near_gain when the two
// lines, taken as straight from hand to kite, touch.
double nearness(const State& state, int viewer, int i, const PlannerWeights& w) {
  if (viewer < 0 || i == viewer || w.near_gain <= 0.0) return 1.0;
  const FlierState& a = state.fliers[viewer];
  const FlierState& b = state.fliers[i];
  const double d = closest_points(a.hand, a.kite.x, b.hand, b.kite.x).distance;
  if (!std::isfinite(d)) return 1.0;
  return 1.0 + w.near_gain * std::exp(-d / std::max(w.near_m, 1e-3));
}

}  // namespace

std::size_t SnapshotPlanner::min_budget_bytes(int players, int viewer, std::size_t match_id_chars) {
  const std::size_t n = static_cast<std::size_t>(std::max(players, 1));
  // The score goes once a second and when it changes: in its snapshot the longest-waiting may
  // have to wait one more, so it needs room beside the rest only as much as a chain does.
  std::size_t biggest = std::max(chain_snap_bytes(kMaxChainPoints), 2 * n);
  if (viewer >= 0 && n > 1) biggest = std::max(biggest, kKiteSnapBytes);
  return snapshot_head_bytes(match_id_chars, 0, snapshot_auth_bytes(viewer)) + (viewer >= 0 ? 1 : n) * kKiteSnapBytes +
         biggest;
}

SnapshotPlan SnapshotPlanner::next(const State& state, std::size_t match_id_chars, std::size_t budget_bytes) {
  const int n = static_cast<int>(state.fliers.size());
  SnapshotPlan plan;
  std::vector<double> score(state.progress.score.begin(), state.progress.score.end());
  plan.score = ++since_score_ >= score_every_ || score != sent_score_;
  if (plan.score) {
    since_score_ = 0;
    sent_score_ = score;
  }
  std::size_t used = snapshot_head_bytes(match_id_chars, plan.score ? n : 0, snapshot_auth_bytes(viewer_));
  kite_sum_.resize(n, 0.0);

  // The others in the order they have waited (ties: kites first, then by player and chain, so
  // that the plan is the same on every run).
  struct Candidate {
    double sum;
    int kind;  // 0 kite, 1 chain
    ChainRef ref;
  };
  std::vector<Candidate> others;
  std::vector<int> kites;
  std::vector<double> near(n, 1.0);
  for (int i = 0; i < n; ++i) near[i] = nearness(state, viewer_, i, w_);
  // The player's own line matters as much as the nearest line to it: where they fight.
  if (viewer_ >= 0 && viewer_ < n) near[viewer_] = *std::max_element(near.begin(), near.end());
  for (int i = 0; i < n; ++i) {
    if (viewer_ < 0 || i == viewer_) {
      kites.push_back(i);
      used += kKiteSnapBytes;
      kite_sum_[i] = 0.0;
    } else {
      kite_sum_[i] += w_.kite * near[i];
      others.push_back({kite_sum_[i], 0, {i, 0}});
    }
  }
  std::map<ChainRef, double> sums;
  for (const ChainRef& r : chain_order(state)) {
    const double w = (r.chain == 0 ? w_.line : r.chain == 1 ? w_.remnant : w_.tail) * near[r.player];
    const auto it = chain_sum_.find(r);
    const double s = (it == chain_sum_.end() ? 0.0 : it->second) + w;
    sums[r] = s;
    others.push_back({s, 1, r});
  }
  chain_sum_ = std::move(sums);  // a chain that went (a remnant that fell off the world) is forgotten
  std::stable_sort(others.begin(), others.end(), [](const Candidate& a, const Candidate& b) {
    if (a.sum != b.sum) return a.sum > b.sum;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.ref < b.ref;
  });
  for (const Candidate& c : others) {
    const std::size_t bytes = c.kind == 0 ? kKiteSnapBytes : chain_snap_bytes(chain_nodes(state, c.ref));
    if (used + bytes > budget_bytes) continue;
    used += bytes;
    if (c.kind == 0) {
      kites.push_back(c.ref.player);
      kite_sum_[c.ref.player] = 0.0;
    } else {
      plan.chains.push_back(c.ref);
      chain_sum_[c.ref] = 0.0;
    }
  }
  std::sort(kites.begin(), kites.end());
  plan.kites = std::move(kites);
  return plan;
}

}  // namespace kenka::net
