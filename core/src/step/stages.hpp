// The stages of step(), in the order of kenka::Stage (stage_profile.hpp), the order step.cpp runs
// them in. Declarations only, each stage defined in the file it names: the step's own below, the
// others in their layer's header (flier/flier_stages.hpp, contact/contact_stages.hpp,
// fight/fight_stages.hpp). Private to core.
//
//   Stage::Wind             advance_wind (step/advance_wind.cpp)
//   Stage::Players          input_valid (step/apply_inputs.cpp), move_players (fight/)
//   Stage::Fliers           move_hand (step/apply_inputs.cpp); reel_line, bend_spars,
//                           kite_aerodynamics, chain_springs, integrate_kite, integrate_chain,
//                           predict_line_tension, fast_projection (flier/)
//   Stage::Contacts         line_contacts, project_touching_chains (contact/)
//   Stage::GroundAndFinish  ground_contact (flier/), finish_substep (step/), the retry's checks
//                           (step/retry.cpp)
//   Stage::CutsAndRules     apply_wear (contact/), flier_finite (flier/), cut_lines, apply_rules
//                           (fight/)
#pragma once

#include <vector>

#include "contact/contact_stages.hpp"
#include "fight/fight_stages.hpp"
#include "flier/flier_stages.hpp"
#include "kenka/world.hpp"

namespace kenka::detail {

struct StepScratch;  // step/step_scratch.hpp

// advance_wind.cpp: the grid's own step, every ticks_per_step ticks (computed ahead on the
// workspace's worker where the model asks for it).
void advance_wind(const Model& model, State& state, StepScratch& scratch, bool& from_ahead);

// apply_inputs.cpp: validate an input; move the hand for substep k of n.
bool input_valid(const Model& model, const FlierModel& flier, const FlierInput& in);
void move_hand(const FlierModel& flier, FlierState& s, const Vec3& hand_start, const Vec3& hand_goal, int substep,
               int substeps, double dt_tick);

// finish_substep.cpp: velocities from positions, tensions.
void finish_substep(const FlierModel& flier, FlierState& s, FlierScratch& scratch, double h);

}  // namespace kenka::detail
