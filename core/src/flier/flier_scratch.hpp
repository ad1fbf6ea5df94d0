// What the fliers' stages work in: each flier's scratch for a substep (the kite's forces and
// effective masses, each chain's masses, drag and multipliers), and the buffers the stages
// share flier after flier. Owned by the step's workspace (step_scratch.hpp); never part of State.
// Private to core.
#pragma once

#include <cstddef>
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
  // The rotation of the attitude the chains were last attached at (attach_to_kite, integrate.cpp):
  // a substep attaches the line and each tail several times between the kite's moves.
  Quat attached_q = Quat(0.0, 0.0, 0.0, 0.0);
  Mat3 attached_R = Mat3::Zero();
};

struct ChainScratch {
  std::vector<Vec3> force;       // per node: springs and gravity
  std::vector<double> mass;      // per node, kg; 0 where inv_mass is 0
  std::vector<double> inv_mass;  // per node; 0 for the hand and for nodes on the kite
  std::vector<double> m_eff;     // per segment: 1 / (w_i + w_(i+1)), 0 between held nodes
  struct MassesFor {             // what mass, inv_mass and m_eff were worked out for (chain_springs.cpp)
    std::vector<double> rest_m;
    double mass_per_m = -1.0;
    int ends = -1;
  } masses_for;
  // Per node, the inverse of M + h D from the implicit drag: 1/(m + h a) across the chain,
  // 1/(m + h b) along its tangent. Zero where inv_mass is zero.
  std::vector<double> w_normal, w_tangent;
  std::vector<double> m_normal;                   // m + h a: 1 / w_normal
  std::vector<Vec3> tangent;                      // per node: the chain's direction there
  std::vector<double> drag_normal, drag_tangent;  // per node: drag coefficients (chain_drag.cpp), N s/m
  bool drag_tangent_zero = false;                 // drag_tangent holds only zeros
  std::vector<Vec3> wind;                         // per node, read at the tick's first substep
  std::vector<Vec3> x_prev;
  std::vector<double> impulse_sum;  // per segment: sum of projection multipliers this substep
  std::vector<double> spring_n;     // per segment: eq. (3) force this substep
  bool must_project = false;        // take a projection step even within tolerance (tension_predictor.cpp)
  bool stepped = false;             // the last project_chain_once took a step (fast_projection.cpp)
  // What the tension predictor's springs pulled, k_i |x_(i+1) - x_i| for the first
  // `pulled_pending` segments, is measured by the projection's next evaluation, which measures
  // those lengths anyway; the predictor leaves their stiffnesses k_i here.
  std::vector<double> predicted_k;
  int pulled_pending = 0;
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
  std::vector<ChainScratch> chains;  // [0] the line, then the tails, then the remnant
  double line_strain = 0.0;          // max_strain(line) as the last fast_projection left it
  int projection_iterations = 0;     // fast_projection's iterations this tick (StepReport)
};

inline ChainEnds line_ends(const FlierModel& f, const FlierState& s) {
  return {false, true, !s.line_cut, f.kite.bridle_body};
}
// What the hand holds after a cut: from the hand to a free end.
inline ChainEnds remnant_ends() {
  return {false, false, true, Vec3::Zero()};
}
// The scratch of a flier's chains: [0] the line, [1 + t] tail t, [1 + tails] the remnant.
inline std::size_t remnant_slot(const FlierState& s) {
  return 1 + s.tails.size();
}
inline ChainEnds tail_ends(const FlierModel& f, std::size_t i) {
  return {true, false, false, f.kite.tails[i].anchor_body};
}
// A segment within this strain of its length (or longer) is taut: it joins the projections'
// systems (fast_projection.cpp, joint_projection.cpp). A straight line at its rest length is
// taut, and leaving such segments out would let each iteration straighten only a few of them.
constexpr double kSlackStrain = 1e-3;

// The chain in scratch slot `slot`; null for the remnant's slot before a cut.
inline const ChainState* chain_of(const FlierState& f, int slot) {
  if (slot == 0) return &f.line;
  if (slot <= static_cast<int>(f.tails.size())) return &f.tails[slot - 1];
  return f.line_cut ? &f.remnant : nullptr;
}
inline ChainState* chain_of(FlierState& f, int slot) {
  return const_cast<ChainState*>(chain_of(static_cast<const FlierState&>(f), slot));
}

// The first segment i whose material span [material_m[i + 1], material_m[i]] holds m, or
// c.segments() where none does. Material coordinates fall from the hand (node 0) to the kite, so
// "the span ends at or below m" is false and then true along the chain: found by bisection, since
// cut_lines asks for every worn spot of every line (bench/RESULTS.md has what a walk cost).
inline int segment_at(const ChainState& c, double m) {
  const int n = c.segments();
  int lo = 0, hi = n;  // the first i with material_m[i + 1] <= m lies in [lo, hi]
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (c.material_m[mid + 1] <= m) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  if (lo < n && c.material_m[lo] >= m) return lo;
  return n;
}

// The fliers' stages' own buffers, reused flier after flier and chain after chain (the fliers
// are stepped one at a time): nothing in them outlives the call that fills them, so a tick
// allocates nothing once they have grown to the longest chain.
struct FlierWork {
  struct Drag {  // chain_drag.cpp
    std::vector<double> len2, inv_len, speed;
    std::vector<double> speed_of, across_of, len_of, term_of, sin_of, inv_of, lg_of;  // a ribbon's passes
  } drag;
  struct Springs {  // chain_springs.cpp
    std::vector<double> len_of, inv_len_of;
  } springs;
  struct Predictor {  // tension_predictor.cpp
    std::vector<double> k, diag, off, len;
    std::vector<Vec3> rhs, dx;
  } predictor;
  struct Aero {  // kite_aerodynamics.cpp: the strips' arms, points and winds, read as one batch
    std::vector<Vec3> arm, at, wind_there;
  } aero;
  struct Projection {        // fast_projection.cpp
    std::vector<Vec3> grad;  // unit e_i: gradient of C_i with respect to x_{i+1}
    std::vector<double> c;   // constraint values
    std::vector<double> diag, off, rhs, mu;
    std::vector<char> active;
    std::vector<double> diag_base, couple;  // the system before rows are dropped
    std::vector<Vec3> x_saved;
    std::vector<double> len, inv_len;  // per segment, this step
  } projection;
};

}  // namespace kenka::detail
