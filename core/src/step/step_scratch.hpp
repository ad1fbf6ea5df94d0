// Everything a tick works in besides the state (StepWorkspace's contents): the fliers' scratch,
// the stages' shared buffers, the contacts' trees, the step's own copies for a tick run again,
// the wind's caches and its worker. Reused tick after tick, so that a tick allocates nothing once
// the buffers have grown; none of it changes a result (a fresh workspace gives the same bits).
// Private to core.
#pragma once

#include <cstdint>
#include <vector>

#include "contact/contact_stats.hpp"
#include "flier/flier_scratch.hpp"
#include "kenka/scratch.hpp"
#include "kenka/stage_profile.hpp"
#include "kenka/wind_workspace.hpp"
#include "kenka/world.hpp"

namespace kenka::detail {

class WindAhead;  // advance_wind.cpp: the next wind step, computed on a thread of its own
void free_scratch(WindAhead* p);

struct StepScratch {
  std::vector<FlierScratch> fliers;  // one a flier, by index
  FlierWork flier_work;              // the fliers' stages' buffers, one flier at a time
  ContactWork contact_work;
  ContactStats contact_stats;  // the current try's
  // The tick's per-flier lists (step.cpp).
  std::vector<FlierInput> in;
  std::vector<FlierState> start;  // the fliers at the tick's start, wear records left out
  ContactState contacts_start;
  std::vector<WearRecord> wear;  // the fliers' wear records, kept aside during the tick
  std::vector<Vec3> hand_start;
  std::vector<std::uint8_t> active, rounds;
  std::vector<double> strain_now, worst_left, worst_contact, excess_of, strain_of;
  // The wind: the grid's caches for the steps made in place, and the worker that makes the next
  // one ahead (started on the first tick that asks for it, joined when the workspace goes).
  WindWorkspace wind;
  ScratchPtr<WindAhead> wind_ahead;
  bool one_tick = false;  // a workspace made for a single tick: it computes nothing ahead
  // The benchmarks' profile (stage_profile.hpp): null, or charged at each stage's end.
  StageProfile* profile = nullptr;
  double stage_mark_s = 0.0;
};

// Charges the time since the last mark to `stage` (nothing without a profile).
void stage_start(StepScratch& scratch);
void stage_done(StepScratch& scratch, Stage stage);

}  // namespace kenka::detail
