// The fliers' stages: each flier alone, every substep (Stage::Fliers), and the ground and the
// finite check (Stage::GroundAndFinish); each defined in the file it names. The step
// (step/stages.hpp) runs them; the contacts use a few (the projection, the kite's correction).
// Private to core.
#pragma once

#include <vector>

#include "flier/flier_scratch.hpp"
#include "kenka/world.hpp"

namespace kenka::detail {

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

// ground_contact.cpp: nothing goes below z = 0; friction on what lies there.
// Returns whether any node of a chain touched the ground.
bool ground_contact(const Model& model, const FlierModel& flier, FlierState& s, FlierScratch& scratch);
// flier_finite.cpp: every number of the flier's state is finite (checked once the tick's tries
// are done; a flier that is not is put back).
bool flier_finite(const FlierState& f);
// Every position of the flier (kite, line, rest of the line, tails) finite and within limit_m of
// the origin on each axis: a flier that is not touches nothing and is put back once the tick's
// tries are done. Finite but absurd is as bad as NaN: a keyframe's line of 1e36 N tensions threw
// its nodes to 1e29 m within a substep, and libccd's penetration search on a 1e29 m capsule never
// ended (the keyframe harness, tests/fuzz/corpus/keyframe/regress-tail-stretched-3km).
bool flier_in_world(const FlierState& f, double limit_m);

}  // namespace kenka::detail
