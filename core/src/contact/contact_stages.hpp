// The contacts' stage (Stage::Contacts), each part defined in the file it names. Private to core.
#pragma once

#include <cstdint>
#include <vector>

#include "contact/contact_stats.hpp"
#include "flier/flier_scratch.hpp"
#include "kenka/world.hpp"

namespace kenka::detail {

// line_contacts.cpp: lines, tails and kites of different fliers touch (FCL broad phase),
// crossings are tracked so that lines cannot pass through each other, friction, and Archard
// wear laid along the lines. Once a substep, after every flier's projection.
// `active` (one flag a flier), when given: only those fliers touch, each other alone (a retry of
// some fliers, step.cpp); the hooks between the others are left as they are.
void line_contacts(const Model& model, State& state, std::vector<FlierScratch>& scratch, double h, ContactStats& stats,
                   ContactWork& work, ContactPass pass = ContactPass::First,
                   const std::vector<std::uint8_t>* active = nullptr);
// joint_projection.cpp: one Newton step of the lengths of the chains that `touches` name and
// of those contacts together, for the fliers in `mask` (the contacts' extra rounds, step.cpp).
void project_touching_chains(const Model& model, State& state, std::vector<FlierScratch>& scratch,
                             const std::vector<LineTouch>& touches, const std::vector<std::uint8_t>& mask,
                             ContactWork& work);
// line_contacts.cpp: lays the tick's wear on the lines, once the tick is done.
void apply_wear(const Model& model, State& state, const std::vector<WearDeposit>& wear, ContactWork& work);

}  // namespace kenka::detail
