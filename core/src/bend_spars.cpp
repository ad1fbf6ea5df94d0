#include "stages.hpp"

namespace kenka::detail {

void bend_spars(const FlierModel& flier, KiteBodyState& kite) {
  const auto& spars = flier.kite.bow_spars;
  if (spars.empty()) {
    kite.span_ratio = 1.0;
    return;
  }
  // The line's pull is shared by the bowed spars; the sail spans as wide as they do on
  // average (S = S_init l'/l, section 3.5).
  const double load = kite.spar_load_n / static_cast<double>(spars.size());
  double ratio = 0.0;
  for (const auto& s : spars) ratio += bend_spar(s.beam, load).projected_ratio;
  kite.span_ratio = ratio / static_cast<double>(spars.size());
}

}  // namespace kenka::detail
