#include "kenka/step_workspace.hpp"

#include "step/step_scratch.hpp"

namespace kenka {

namespace detail {

void free_scratch(StepScratch* p) {
  delete p;
}

void stage_start(StepScratch& s) {
  if (s.profile && s.profile->now_s) s.stage_mark_s = s.profile->now_s();
}

void stage_done(StepScratch& s, Stage stage) {
  if (!s.profile || !s.profile->now_s) return;
  const double t = s.profile->now_s();
  s.profile->seconds[static_cast<int>(stage)] += t - s.stage_mark_s;
  s.stage_mark_s = t;
}

}  // namespace detail

detail::StepScratch& StepWorkspace::scratch() {
  return scratch_.get();
}

void StepWorkspace::set_profile(StageProfile* profile) {
  scratch_.get().profile = profile;
}

}  // namespace kenka
