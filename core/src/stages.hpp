// The stages of step(), one file each, in the order step.cpp calls them. Private to core.
#pragma once

#include <cstdint>
#include <limits>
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
// "the span ends at or below m" is false and then true along the chain: found by bisection. (A
// walk from the hand for each worn spot that cut_lines looks at had been 4.7 % of seconds 80-110
// of the standard match at 16 kites, where every line has many such spots.)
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

// flier_finite.cpp: every number of the flier's state is finite.
bool flier_finite(const FlierState& f);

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
void advance_wind(const Model& model, State& state, bool& from_ahead);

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
// `sample_wind`: read the wind at the nodes afresh (the tick's first substep); otherwise the
// winds read earlier in the tick are used again, unless the reel changed the nodes since.
void integrate_chain(const Model& model, const WindGridState& wind, const ChainMaterial& mat, const ChainEnds& ends,
                     ChainState& c, ChainScratch& cs, double h, bool sample_wind = true);
// Puts the chain's kite-attached node where the kite now is.
void attach_to_kite(const ChainEnds& ends, const KiteBodyState& kite, ChainState& c);

// chain_drag.cpp: the drag coefficients of every node (cs.tangent, drag_normal, drag_tangent),
// for the implicit update; one node's, for tests.
void chain_drag(const Model& model, const ChainMaterial& mat, const ChainState& c, const Vec3* wind, ChainScratch& cs);
struct NodeDrag {
  Vec3 tangent;
  double normal_coef;   // F_n = normal_coef * (wind - v)_n, N s/m
  double tangent_coef;  // F_t = tangent_coef * (wind - v)_t
};
NodeDrag chain_node_drag(const Model& model, const ChainMaterial& mat, const ChainState& c, int j, const Vec3& wind);

// tension_predictor.cpp: the line's last tension, applied implicitly before the projection;
// sets the line's impulse_sum to what it pulled.
void predict_line_tension(const FlierModel& flier, FlierState& s, FlierScratch& scratch, double h);
// fast_projection.cpp: inextensibility for the line and tails together with the kite.
// Returns the largest strain left; scratch.line_strain is the line's alone.
double fast_projection(const Model& model, const FlierModel& flier, FlierState& s, FlierScratch& scratch, double h);

// line_contacts.cpp: lines, tails and kites of different fliers touch (FCL broad phase),
// crossings are tracked so that lines cannot pass through each other, friction, and Archard
// wear laid along the lines. Once a substep, after every flier's projection.
struct WearDeposit {
  int flier;
  double lo_m, hi_m;  // material coordinates it is spread over
  double volume_m3;
  int cutter;
};
// A box in the world (the broad phase's, margins included), grown over a tick's substeps.
struct SweptBox {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void grow(const Vec3& a, const Vec3& b) {
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
  }
  bool overlaps(const SweptBox& o) const {
    return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
  }
};
// Segments a swept box covers: 4 m of a line of 1 m segments, coarse enough to be tested all
// against all, fine enough that a line's box is not the whole sky.
constexpr int kSweptSegments = 4;

// A line-on-line contact a contact pass pushed apart: segment `seg_a` of chain `slot_a` (a
// scratch slot: 0 the line, 1 + t tail t, then the remnant) of flier `flier_a` at parameter t,
// and the same for b at u; n points from a to b, and the two must stay r_sum apart along it.
struct LineTouch {
  int flier_a = 0, slot_a = 0, seg_a = 0;
  double t = 0.0;
  int flier_b = 0, slot_b = 0, seg_b = 0;
  double u = 0.0;
  Vec3 n = Vec3::Zero();
  double r_sum_m = 0.0;
};

// What the contacts found in one try of a tick, by flier (a segment pair's first flier, a kite
// contact's kite), so that a tick run again for some fliers keeps what it found for the
// others (step.cpp).
struct ContactStats {
  std::vector<int> line_contacts, kite_contacts;
  std::vector<double> max_penetration_m;
  std::vector<MatchEvent> new_contacts;
  std::vector<WearDeposit> wear;  // laid on the lines once the tick is done (a retried tick drops them)
  // near[a * fliers + b]: some object of a and some object of b were broad-phase candidates
  // in some substep (their margins overlapped).
  std::vector<std::uint8_t> near;
  // moved[flier]: a contact pushed some node or the kite of it in a pass of this substep (push,
  // push_apart). The others' lines are as their last projection left them
  // (FlierScratch::line_strain).
  std::vector<std::uint8_t> moved;
  // swept[flier][1 + slot][block]: the broad phase's boxes of each kSweptSegments segments of
  // a chain over the substeps; [flier][0][0] the kite's.
  std::vector<std::vector<std::vector<SweptBox>>> swept;
  std::vector<LineTouch> touches;  // the line-on-line contacts of the last pass
  explicit ContactStats(std::size_t fliers = 0)
      : line_contacts(fliers),
        kite_contacts(fliers),
        max_penetration_m(fliers),
        near(fliers * fliers),
        moved(fliers),
        swept(fliers) {}
  // As ContactStats(fliers), keeping the buffers of the counts (step.cpp reuses one a tick).
  void reset(std::size_t fliers) {
    line_contacts.assign(fliers, 0);
    kite_contacts.assign(fliers, 0);
    max_penetration_m.assign(fliers, 0.0);
    new_contacts.clear();
    wear.clear();
    near.assign(fliers * fliers, 0);
    moved.assign(fliers, 0);
    swept.assign(fliers, {});
    touches.clear();
  }
};
// Lays the tick's wear on the lines.
void apply_wear(const Model& model, State& state, const std::vector<WearDeposit>& wear);
// `Again`: a second round in the same substep, after the lines were projected once more; it
// lays no wear (the first round counted the substep's slide) and counts no contacts.
enum class ContactPass { First, Again };

// joint_projection.cpp: one Newton step of the lengths of the chains that `touches` name and
// of those contacts together, for the fliers in `mask` (the contacts' extra rounds, step.cpp).
void project_touching_chains(const Model& model, State& state, std::vector<FlierScratch>& scratch,
                             const std::vector<LineTouch>& touches, const std::vector<std::uint8_t>& mask);
// `active` (one flag a flier), when given: only those fliers touch, each other alone (a retry of
// some fliers, step.cpp); the hooks between the others are left as they are.
void line_contacts(const Model& model, State& state, std::vector<FlierScratch>& scratch, double h, ContactStats& stats,
                   ContactPass pass = ContactPass::First, const std::vector<std::uint8_t>* active = nullptr);

// cut_lines.cpp: a line breaks where its worn cross-section can no longer carry its tension.
void cut_lines(const Model& model, State& state, std::vector<MatchEvent>& events);

// ground_players.cpp: the players' bodies on the ground (Box2D), moved by their inputs; the
// hand's goal from the device position. Returns the hands' goals.
void move_players(const Model& model, State& state, const Inputs& inputs, std::vector<FlierInput>& hands,
                  int& rejected);

// rules.cpp: kites down, the last one flying, the clock, the score.
void apply_rules(const Model& model, State& state, std::vector<MatchEvent>& events);

// ground_contact.cpp: nothing goes below z = 0; friction on what lies there.
// Returns whether any node of a chain touched the ground.
bool ground_contact(const Model& model, const FlierModel& flier, FlierState& s, FlierScratch& scratch);

// finish_substep.cpp: velocities from positions, tensions.
void finish_substep(const FlierModel& flier, FlierState& s, FlierScratch& scratch, double h);

// Moves the kite by a position-level impulse at lever_world, through the same effective
// inverse mass and inertia the projection uses; shared by the projection and the contacts.
void apply_kite_correction(const KiteModel& km, KiteBodyState& kite, KiteScratch& ks, const Vec3& lever_world,
                           const Vec3& impulse_like);

}  // namespace kenka::detail
