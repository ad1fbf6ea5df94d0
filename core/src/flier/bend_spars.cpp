#include "flier/flier_stages.hpp"

namespace kenka::detail {

void bend_spars(const FlierModel& flier, KiteBodyState& kite) {
  const auto& spars = flier.kite.bow_spars;
  if (spars.empty()) {
    kite.span_ratio = 1.0;
    return;
  }
  // The sail spans as wide as the bowed spars do on average (S = S_init l'/l, section 3.5),
  // each bent as bent_spars() bends it (no list made: this runs every substep).
  const double load = kite.spar_load_n / static_cast<double>(spars.size());
  double ratio = 0.0;
  for (const auto& s : spars) ratio += bend_spar(s.beam, load).projected_ratio;
  kite.span_ratio = ratio / static_cast<double>(spars.size());
}

}  // namespace kenka::detail

namespace kenka {

std::vector<BentSpar> bent_spars(const FlierModel& flier, const KiteBodyState& kite) {
  const auto& spars = flier.kite.bow_spars;
  std::vector<BentSpar> out;
  out.reserve(spars.size());
  // The line's pull is shared by the bowed spars.
  const double load = spars.empty() ? 0.0 : kite.spar_load_n / static_cast<double>(spars.size());
  for (const auto& s : spars) out.push_back(bend_spar(s.beam, load));
  return out;
}

}  // namespace kenka
