#include "contact/hooks.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "contact/contact_geometry.hpp"
#include "flier/flier_scratch.hpp"

namespace kenka::detail {

void merge_hooks(const Model& model, State& state, const HookPass& pass, const std::vector<std::uint8_t>* active) {
  const ContactModel& cm = model.contacts;
  // A hook not met this substep is kept while its two segments still cross (seen along the
  // normal) within the release distance of each other (a strong push can part them for a
  // substep or two); lines that lie side by side no longer cross, and their hooks go. Two hooks
  // of one crossing (within kMatch_m along both lines) become one, the one met this substep
  // first: the count stays that of the crossings, however long lines lie tangled.
  struct Kept {
    Hook hook;
    int rank;  // 0 met this substep (or not this retry's to touch), 1 new, 2 kept unmet
  };
  std::vector<Hook>& hooks = state.contacts.hooks;
  const std::vector<std::uint8_t>& matched = pass.matched;
  std::vector<Kept> kept;
  for (std::size_t k = 0; k < hooks.size(); ++k) {
    const Hook& hk = hooks[k];
    if (matched[k] || !is_active(active, hk.flier_a) || !is_active(active, hk.flier_b)) {
      kept.push_back({hk, 0});
      continue;
    }
    const ChainState* ca = chain_of(state.fliers[hk.flier_a], hk.chain_a);
    const ChainState* cb = chain_of(state.fliers[hk.flier_b], hk.chain_b);
    if (!ca || !cb) continue;
    const int ia = segment_at(*ca, hk.s_a_m), ib = segment_at(*cb, hk.s_b_m);
    if (ia == ca->segments() || ib == cb->segments()) continue;
    const Vec3 &a0 = ca->x[ia], &a1 = ca->x[ia + 1], &b0 = cb->x[ib], &b1 = cb->x[ib + 1];
    double t = 0.0, u = 0.0;
    if (segments_cross(a0, a1, b0, b1, t, u) && closest_points(a0, a1, b0, b1).distance < cm.hook_release_m) {
      kept.push_back({hk, 2});
    }
  }
  for (const Hook& hk : pass.fresh) kept.push_back({hk, 1});
  // By chains, then rank, then place: each crossing's best hook comes first and stays.
  std::sort(kept.begin(), kept.end(), [](const Kept& a, const Kept& b) {
    return std::make_tuple(a.hook.flier_a, a.hook.chain_a, a.hook.flier_b, a.hook.chain_b, a.rank, a.hook.s_a_m,
                           a.hook.s_b_m) < std::make_tuple(b.hook.flier_a, b.hook.chain_a, b.hook.flier_b,
                                                           b.hook.chain_b, b.rank, b.hook.s_a_m, b.hook.s_b_m);
  });
  std::vector<Hook> unique;
  std::size_t pair_start = 0;  // where this chain pair's hooks begin in `unique`
  for (const Kept& k : kept) {
    if (pair_start < unique.size() && !same_chains(unique[pair_start], k.hook)) pair_start = unique.size();
    bool duplicate = false;
    for (std::size_t q = pair_start; q < unique.size() && !duplicate; ++q) {
      duplicate =
          std::abs(unique[q].s_a_m - k.hook.s_a_m) < kMatch_m && std::abs(unique[q].s_b_m - k.hook.s_b_m) < kMatch_m;
    }
    if (!duplicate) unique.push_back(k.hook);
  }
  std::sort(unique.begin(), unique.end(), [](const Hook& a, const Hook& b) {
    return std::make_tuple(a.flier_a, a.chain_a, a.flier_b, a.chain_b, a.s_a_m) <
           std::make_tuple(b.flier_a, b.chain_a, b.flier_b, b.chain_b, b.s_a_m);
  });
  hooks = std::move(unique);
}

}  // namespace kenka::detail
