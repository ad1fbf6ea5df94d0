// The stages of step(), one file each, in the order step.cpp calls them. Private to core.
#pragma once

#include <vector>

#include "kenka/world.hpp"

namespace kenka::detail {

// Scratch for one flier during one substep; reused, never part of State.
struct KiteScratch {
  Vec3 force_world = Vec3::Zero();
  Vec3 torque_body = Vec3::Zero();
  Vec3 damping_n_m_s = Vec3::Zero();          // M = -damping .* w_body (body axes), integrated implicitly
  double drag_n_s_m = 0.0;                    // |dF_aero/dv|, for the linearly implicit translation
  double inv_mass = 1.0;                      // 1 / (m + h drag): what the projection moves
  Mat3 inv_inertia_world = Mat3::Identity();  // (I + h D)^-1 in world axes: what the projection moves
  Vec3 x_prev = Vec3::Zero();
  Quat q_prev = Quat::Identity();
  Vec3 dx_correction = Vec3::Zero();      // position corrections this substep (projection, ground)
  Vec3 dtheta_correction = Vec3::Zero();  // rotation corrections, world frame
};

struct ChainScratch {
  std::vector<Vec3> force;       // per node: springs and gravity
  std::vector<double> inv_mass;  // per node; 0 for the hand and for nodes on the kite
  // Per node, the inverse of M + h D from the implicit drag: 1/(m + h a) across the chain,
  // 1/(m + h b) along its tangent. Zero where inv_mass is zero.
  std::vector<double> w_normal, w_tangent;
  std::vector<Vec3> tangent;
  std::vector<Vec3> wind;  // per node, this substep
  std::vector<Vec3> x_prev;
  std::vector<double> impulse_sum;  // per segment: sum of projection multipliers this substep
  std::vector<double> spring_n;     // per segment: eq. (3) force this substep
};

// Which chain ends sit on the kite. A line runs hand -> bridle; a tail runs anchor -> free.
struct ChainEnds {
  bool first_on_kite = false;
  bool last_on_kite = false;
  bool first_on_hand = false;
  Vec3 kite_point_body = Vec3::Zero();
};

struct FlierScratch {
  KiteScratch kite;
  std::vector<ChainScratch> chains;  // [0] the line, then the tails
};

inline ChainEnds line_ends(const FlierModel& f) {
  return {false, true, true, f.kite.bridle_body};
}
inline ChainEnds tail_ends(const FlierModel& f, std::size_t i) {
  return {true, false, false, f.kite.tails[i].anchor_body};
}

// apply_inputs.cpp: validate an input; move the hand for substep k of n.
bool input_valid(const Model& model, const FlierModel& flier, const FlierInput& in);
void move_hand(const FlierModel& flier, FlierState& s, const Vec3& hand_start, const Vec3& hand_goal, int substep,
               int substeps, double dt_tick);

// reel.cpp: let line out (rate > 0) or in at the hand; splits and merges the hand segment.
void reel_line(const FlierModel& flier, FlierState& s, double rate_m_s, double h);

// wind.cpp: the wind at a point; the grid's own step, every ticks_per_step ticks.
Vec3 wind_at(const Model& model, const WindGridState& wind, const Vec3& p);
void wind_at_batch(const Model& model, const WindGridState& wind, const std::vector<Vec3>& points,
                   std::vector<Vec3>& out);
void advance_wind(const Model& model, State& state);

// bend_spars.cpp: span ratio l'/l from the line tension (3.5).
void bend_spars(const FlierModel& flier, KiteBodyState& kite);

// kite_aerodynamics.cpp: lift, drag, moments and yaw damping on the kite (3.2, 3.3, 3.6).
void kite_aerodynamics(const Model& model, const WindGridState& wind, const FlierModel& flier, KiteBodyState& kite,
                       KiteScratch& out);

// chain_springs.cpp: masses, gravity and eq. (3) springs; forces at kite ends go to the kite.
void chain_springs(const Model& model, const ChainMaterial& mat, const ChainEnds& ends, const KiteModel& kite_model,
                   const KiteBodyState& kite, const ChainState& c, ChainScratch& cs, KiteScratch& ks, double h);

// integrate.cpp: symplectic Euler for the kite; particles with implicit drag (chain_drag).
void integrate_kite(const Model& model, const FlierModel& flier, KiteBodyState& kite, KiteScratch& ks, double h);
void integrate_chain(const Model& model, const WindGridState& wind, const ChainMaterial& mat, const ChainEnds& ends,
                     ChainState& c, ChainScratch& cs, double h);
// Puts the chain's kite-attached node where the kite now is.
void attach_to_kite(const ChainEnds& ends, const KiteBodyState& kite, ChainState& c);

// chain_drag.cpp: the drag coefficients of a node, for the implicit update.
struct NodeDrag {
  Vec3 tangent;
  double normal_coef;   // F_n = normal_coef * (wind - v)_n, N s/m
  double tangent_coef;  // F_t = tangent_coef * (wind - v)_t
};
NodeDrag chain_node_drag(const Model& model, const ChainMaterial& mat, const ChainState& c, int j, const Vec3& wind);

// fast_projection.cpp: inextensibility for the line and tails together with the kite.
// Returns the largest strain left.
double fast_projection(const Model& model, const FlierModel& flier, FlierState& s, FlierScratch& scratch, double h);

// ground_contact.cpp: nothing goes below z = 0; friction on what lies there.
void ground_contact(const Model& model, const FlierModel& flier, FlierState& s, FlierScratch& scratch);

// finish_substep.cpp: velocities from positions, tensions.
void finish_substep(const FlierModel& flier, FlierState& s, FlierScratch& scratch, double h);

// Moves the kite by a position-level impulse at lever_world, through the same effective
// inverse mass and inertia the projection uses; shared by the projection and the contacts.
void apply_kite_correction(const KiteModel& km, KiteBodyState& kite, KiteScratch& ks, const Vec3& lever_world,
                           const Vec3& impulse_like);

}  // namespace kenka::detail
