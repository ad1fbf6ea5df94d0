// The scratch and the threads a match's or a flight's steps work in, held by whoever owns the
// match (Match, Flight, the host, a replay's player) and passed to every step(), as Box2D passes
// its b2StepContext, Jolt a caller's TempAllocator and MuJoCo the stack in mjData: reused
// buffers, so that a tick allocates nothing; caches of what depends only on the model (the
// wind's multigrid hierarchy, the broad phase's trees); the worker thread that computes the next
// wind step ahead (WindModel::run_ahead); the benchmarks' stage profile.
//
// None of it is state: a fresh workspace gives the same bits, and a copy of a workspace is a
// fresh one (so a Match copies as a snapshot: its model and state). A workspace serves one
// stepping thread at a time; two matches stepped at once hold one each.
#pragma once

#include "kenka/scratch.hpp"
#include "kenka/stage_profile.hpp"

namespace kenka {

namespace detail {
struct StepScratch;  // step_scratch.hpp
void free_scratch(StepScratch* p);
}  // namespace detail

class StepWorkspace {
 public:
  // The steps charge each stage's time to `profile` (nullptr: none, the default).
  void set_profile(StageProfile* profile);
  detail::StepScratch& scratch();  // the core's

 private:
  ScratchPtr<detail::StepScratch> scratch_;
};

}  // namespace kenka
