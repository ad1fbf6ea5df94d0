#include "step/retry.hpp"

#include <algorithm>

#include "step/retry_islands.hpp"
#include "step/step_scratch.hpp"

namespace kenka::detail {

RetryController::RetryController(const Model& model, std::size_t fliers)
    : fliers_(fliers), base_(std::clamp(model.substeps, 1, kMaxSubsteps)), substeps_(base_) {}

RetryDecision RetryController::decide(StepScratch& ws) {
  std::vector<std::uint8_t>& active = ws.active;
  if (retried() && grow_retry(ws.contact_stats, first_, island_, active)) return RetryDecision::Widen;
  const int n = substeps_;
  double excess = 0.0;
  bool tolerable = true, within_bound = true;
  ws.excess_of.assign(fliers_, 0.0);
  for (std::size_t i = 0; i < fliers_; ++i) {
    if (!active[i]) continue;
    const double left = ws.worst_left[i], contact = ws.worst_contact[i];
    ws.excess_of[i] = std::max(left / kRetryStrain, contact / kRetryContactStrain);
    excess = std::max(excess, ws.excess_of[i]);
    tolerable = tolerable && left <= kTolerableStrain && contact <= kTolerableContactStrain;
    within_bound = within_bound && left <= kLineBoundStrain && contact <= kLineBoundStrain;
  }
  if (excess <= 1.0 || n >= kMaxSubsteps || (n > base_ && tolerable && excess > kRetryMinGain * last_excess_) ||
      (n > base_ && within_bound && excess > best_excess_)) {
    return RetryDecision::Accept;
  }
  if (!retried()) {
    island_ = islands(ws.contact_stats, ws.contacts_start, fliers_);
    std::fill(active.begin(), active.end(), 0);
    for (std::size_t i = 0; i < fliers_; ++i) {
      if (ws.excess_of[i] > 1.0) activate_island(island_, island_[i], active);
    }
    first_ = std::move(ws.contact_stats);
  }
  last_excess_ = excess;
  best_excess_ = n == base_ ? excess : std::min(best_excess_, excess);
  substeps_ *= 2;
  return RetryDecision::Refine;
}

void RetryController::merge_stats(StepScratch& ws) {
  if (retried()) ws.contact_stats = merge(std::move(first_), std::move(ws.contact_stats), ws.active);
}

}  // namespace kenka::detail
