// The stages of step(), declared in the order of kenka::Stage (stage_profile.hpp), which is the
// order step.cpp runs them in; each is defined in the file it names. Declarations only: the
// scratch they work in is in flier_scratch.hpp and contact_stats.hpp. Private to core.
#pragma once

#include <cstdint>
#include <vector>

#include "contact_stats.hpp"
#include "flier_scratch.hpp"
#include "kenka/world.hpp"

namespace kenka::detail {

struct StepScratch;  // step_scratch.hpp

// ---- Stage::Wind ----------------------------------------------------------------------------
// wind.cpp: the grid's own step, every ticks_per_step ticks (computed ahead on the workspace's
// worker where the model asks for it); the wind at a point, for the stages below.
void advance_wind(const Model& model, State& state, StepScratch& scratch, bool& from_ahead);
Vec3 wind_at(const Model& model, const WindGridState& wind, const Vec3& p);
void wind_at_batch(const Model& model, const WindGridState& wind, const std::vector<Vec3>& points,
                   std::vector<Vec3>& out);

// ---- Stage::Players -------------------------------------------------------------------------
// apply_inputs.cpp: validate an input.
bool input_valid(const Model& model, const FlierModel& flier, const FlierInput& in);
// ground_players.cpp: the players' bodies on the ground (Box2D), moved by their inputs; the
// hand's goal from the device position. Returns the hands' goals.
void move_players(const Model& model, State& state, const Inputs& inputs, std::vector<FlierInput>& hands,
                  int& rejected);

// ---- Stage::Fliers, each flier on its own ---------------------------------------------------
// apply_inputs.cpp: move the hand for substep k of n.
void move_hand(const FlierModel& flier, FlierState& s, const Vec3& hand_start, const Vec3& hand_goal, int substep,
               int substeps, double dt_tick);
// reel.cpp: let line out (rate > 0) or in at the hand; splits and merges the hand segment.
void reel_line(const FlierModel& flier, FlierState& s, double rate_m_s, double h);
// bend_spars.cpp: span ratio l'/l from the line tension (3.5).
void bend_spars(const FlierModel& flier, KiteBodyState& kite);
// kite_aerodynamics.cpp: lift, drag, moments and yaw damping on the kite (3.2, 3.3, 3.6).
void kite_aerodynamics(const Model& model, const WindGridState& wind, const FlierModel& flier, KiteBodyState& kite,
                       KiteScratch& out, FlierWork& work);
// chain_springs.cpp: masses, gravity and eq. (3) springs; forces at kite ends go to the kite.
void chain_springs(const Model& model, const ChainMaterial& mat, const ChainEnds& ends, const KiteModel& kite_model,
                   const KiteBodyState& kite, const ChainState& c, ChainScratch& cs, KiteScratch& ks, double h,
                   FlierWork& work);
// integrate.cpp: symplectic Euler for the kite; particles with implicit drag (chain_drag).
void integrate_kite(const Model& model, const FlierModel& flier, KiteBodyState& kite, KiteScratch& ks, double h);
// `sample_wind`: read the wind at the nodes afresh (the tick's first substep); otherwise the
// winds read earlier in the tick are used again, unless the reel changed the nodes since.
void integrate_chain(const Model& model, const WindGridState& wind, const ChainMaterial& mat, const ChainEnds& ends,
                     ChainState& c, ChainScratch& cs, double h, FlierWork& work, bool sample_wind = true);
// Puts the chain's kite-attached node where the kite now is (ks keeps the attitude's rotation).
void attach_to_kite(const ChainEnds& ends, const KiteBodyState& kite, KiteScratch& ks, ChainState& c);
// chain_drag.cpp: the drag coefficients of every node (cs.tangent, drag_normal, drag_tangent),
// for the implicit update; one node's, for tests.
void chain_drag(const Model& model, const ChainMaterial& mat, const ChainState& c, const Vec3* wind, ChainScratch& cs,
                FlierWork& work);
struct NodeDrag {
  Vec3 tangent;
  double normal_coef;   // F_n = normal_coef * (wind - v)_n, N s/m
  double tangent_coef;  // F_t = tangent_coef * (wind - v)_t
};
NodeDrag chain_node_drag(const Model& model, const ChainMaterial& mat, const ChainState& c, int j, const Vec3& wind);
// tension_predictor.cpp: the line's last tension, applied implicitly before the projection;
// sets the line's impulse_sum to what it pulled.
void predict_line_tension(const FlierModel& flier, FlierState& s, FlierScratch& scratch, double h, FlierWork& work);
// fast_projection.cpp: inextensibility for the line and tails together with the kite.
// Returns the largest strain left; scratch.line_strain is the line's alone.
double fast_projection(const Model& model, const FlierModel& flier, FlierState& s, FlierScratch& scratch, double h,
                       FlierWork& work);
// Moves the kite by a position-level impulse at lever_world, through the same effective
// inverse mass and inertia the projection uses; shared by the projection and the contacts.
void apply_kite_correction(const KiteModel& km, KiteBodyState& kite, KiteScratch& ks, const Vec3& lever_world,
                           const Vec3& impulse_like);

// ---- Stage::Contacts ------------------------------------------------------------------------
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

// ---- Stage::GroundAndFinish -----------------------------------------------------------------
// ground_contact.cpp: nothing goes below z = 0; friction on what lies there.
// Returns whether any node of a chain touched the ground.
bool ground_contact(const Model& model, const FlierModel& flier, FlierState& s, FlierScratch& scratch);
// finish_substep.cpp: velocities from positions, tensions.
void finish_substep(const FlierModel& flier, FlierState& s, FlierScratch& scratch, double h);
// flier_finite.cpp: every number of the flier's state is finite (checked once the tick's tries
// are done; a flier that is not is put back).
bool flier_finite(const FlierState& f);

// ---- Stage::CutsAndRules --------------------------------------------------------------------
// cut_lines.cpp: a line breaks where its worn cross-section can no longer carry its tension.
void cut_lines(const Model& model, State& state, std::vector<MatchEvent>& events);
// rules.cpp: kites down, the last one flying, the clock, the score.
void apply_rules(const Model& model, State& state, std::vector<MatchEvent>& events);

}  // namespace kenka::detail
