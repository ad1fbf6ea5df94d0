// The islands of a tick's retry (retry_islands.hpp).
#include "step/retry_islands.hpp"

#include <algorithm>
#include <tuple>

namespace kenka::detail {

namespace {

// Whether some box that flier a swept in one try meets one that b swept in another.
bool swept_meet(const ContactStats& try_a, std::size_t a, const ContactStats& try_b, std::size_t b) {
  for (const auto& chain_a : try_a.swept[a]) {
    for (const SweptBox& box_a : chain_a) {
      for (const auto& chain_b : try_b.swept[b]) {
        for (const SweptBox& box_b : chain_b) {
          if (box_a.overlaps(box_b)) return true;
        }
      }
    }
  }
  return false;
}

}  // namespace

std::vector<int> islands(const ContactStats& tried, const ContactState& hooked, std::size_t fliers) {
  std::vector<int> root(fliers);
  for (std::size_t i = 0; i < fliers; ++i) root[i] = static_cast<int>(i);
  const auto find = [&](int i) {
    while (root[i] != i) i = root[i] = root[root[i]];
    return i;
  };
  const auto unite = [&](int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) root[std::max(a, b)] = std::min(a, b);
  };
  for (std::size_t a = 0; a < fliers; ++a) {
    for (std::size_t b = a + 1; b < fliers; ++b) {
      if (tried.near[a * fliers + b]) unite(static_cast<int>(a), static_cast<int>(b));
    }
  }
  for (const Hook& hk : hooked.hooks) unite(hk.flier_a, hk.flier_b);
  std::vector<int> island(fliers);
  for (std::size_t i = 0; i < fliers; ++i) island[i] = find(static_cast<int>(i));
  return island;
}

void activate_island(const std::vector<int>& island, int which, std::vector<std::uint8_t>& active) {
  for (std::size_t i = 0; i < island.size(); ++i) {
    if (island[i] == which) active[i] = 1;
  }
}

bool grow_retry(const ContactStats& retry, const ContactStats& first, const std::vector<int>& island,
                std::vector<std::uint8_t>& active) {
  const std::size_t fliers = active.size();
  std::vector<std::uint8_t> joining(fliers, 0);
  for (std::size_t a = 0; a < fliers; ++a) {
    if (!active[a]) continue;
    for (std::size_t b = 0; b < fliers; ++b) {
      if (!active[b] && !joining[b] && swept_meet(retry, a, first, b)) joining[b] = 1;
    }
  }
  bool grew = false;
  for (std::size_t b = 0; b < fliers; ++b) {
    if (joining[b]) {
      activate_island(island, island[b], active);
      grew = true;
    }
  }
  return grew;
}

void restore_hooks(ContactState& now, const ContactState& at_start, const std::vector<std::uint8_t>& active) {
  std::vector<Hook> hooks;
  for (const Hook& hk : now.hooks) {
    if (!active[hk.flier_a] && !active[hk.flier_b]) hooks.push_back(hk);
  }
  for (const Hook& hk : at_start.hooks) {
    if (active[hk.flier_a] || active[hk.flier_b]) hooks.push_back(hk);
  }
  // line_contacts.cpp's order; stable, so that a retry of every flier starts from the hooks as
  // they were.
  std::stable_sort(hooks.begin(), hooks.end(), [](const Hook& a, const Hook& b) {
    return std::make_tuple(a.flier_a, a.chain_a, a.flier_b, a.chain_b, a.s_a_m) <
           std::make_tuple(b.flier_a, b.chain_a, b.flier_b, b.chain_b, b.s_a_m);
  });
  now.hooks = std::move(hooks);
}

ContactStats merge(ContactStats first, ContactStats retry, const std::vector<std::uint8_t>& active) {
  ContactStats out = std::move(retry);
  for (std::size_t i = 0; i < active.size(); ++i) {
    if (active[i]) continue;
    out.line_contacts[i] = first.line_contacts[i];
    out.kite_contacts[i] = first.kite_contacts[i];
    out.max_penetration_m[i] = first.max_penetration_m[i];
  }
  std::vector<MatchEvent> events;
  for (const MatchEvent& e : first.new_contacts) {
    if (!active[e.player]) events.push_back(e);
  }
  events.insert(events.end(), out.new_contacts.begin(), out.new_contacts.end());
  out.new_contacts = std::move(events);
  std::vector<WearDeposit> wear;
  for (const WearDeposit& d : first.wear) {
    if (!active[d.flier]) wear.push_back(d);
  }
  wear.insert(wear.end(), out.wear.begin(), out.wear.end());
  out.wear = std::move(wear);
  return out;
}

}  // namespace kenka::detail
