// The retry controller: whether a try of the tick stands, or the tick is run again from its
// start, for which fliers and at how many substeps.
//
// A jerk in a strong wind (a line snapping taut, a launch in a gale) can stretch a line more in
// one substep than the projection can take back; then the tick is run again with twice the
// substeps, and again while each doubling helps, for the fliers that left a line stretched and
// those the contacts couple them with this tick (their islands, retry_islands.hpp), the others'
// substeps standing as they were. A retry that comes near a flier outside it takes that flier's
// island in and runs again at the same substeps. The decisions depend only on the state, so the
// retry is as deterministic as the rest. The figures behind the limits below are in
// bench/RESULTS.md (sessions 9-18).
#pragma once

#include <cstdint>
#include <vector>

#include "contact/contact_stats.hpp"
#include "kenka/world.hpp"

namespace kenka::detail {

struct StepScratch;

// The projection's strain left that calls for a retry.
constexpr double kRetryStrain = 1e-3;
// What contacts and the ground leave stretched at the end of a substep is taken back by the next
// substep's projection: it calls for a retry only when it is large and kContactRounds more
// rounds of the projection and the contacts in that substep (step.cpp) have not taken it back.
constexpr double kRetryContactStrain = 5e-3;
constexpr int kContactRounds = 4;
constexpr int kMaxSubsteps = 64;
// A retry that leaves the line within kTolerableStrain and has not cut the worst excess over the
// limits by kRetryMinGain is the last: a tangle of lines pressed together stays about as
// stretched however fine the substeps, and each doubling costs as much as all the tries before
// it. Larger strains (a jerk in a gale, a line sawn hard) go on to the finest substeps, where
// halving the substep may not help at first and still does later.
constexpr double kTolerableStrain = 3e-3;
// The same for what the contacts leave, up to the 1 % the lines are held to (issue #2).
constexpr double kTolerableContactStrain = 1e-2;
constexpr double kRetryMinGain = 0.75;
// A retry that leaves the lines within that 1 % but more excess than an earlier try of the tick
// is the last too: some tangles grow worse with finer substeps.
constexpr double kLineBoundStrain = 1e-2;

// What follows a try of the tick.
enum class RetryDecision {
  Accept,  // the try stands
  Widen,   // the retry met fliers outside it: they join, at the same substeps
  Refine,  // run again the fliers whose islands left a line stretched, at twice the substeps
};

// One tick's tries. The fliers a try is for are StepScratch::active; what each left is in
// worst_left and worst_contact (the projection's and the contacts' largest strains, per flier).
class RetryController {
 public:
  RetryController(const Model& model, std::size_t fliers);
  int substeps() const { return substeps_; }
  bool retried() const { return !island_.empty(); }

  // After a try: what follows. For Widen and Refine, ws.active names the fliers to run again
  // (put back to the tick's start by the caller); Refine doubles substeps().
  RetryDecision decide(StepScratch& ws);
  // Once the tick is done: ws.contact_stats becomes what the tick found (a retry's for its
  // fliers, the first try's for the others).
  void merge_stats(StepScratch& ws);

 private:
  std::size_t fliers_;
  int base_, substeps_;
  std::vector<int> island_;  // each flier's island, set after the first try when it is run again
  ContactStats first_;       // the first try's, kept only when it is run again
  double last_excess_ = 0.0, best_excess_ = 0.0;
};

}  // namespace kenka::detail
