// What the contacts work in and find: wear to lay, the broad phase's swept boxes, the touches
// the joint projection takes up, per-flier counts (ContactStats, one a try of a tick), and the
// contacts' own scratch kept from substep to substep (ContactWork). Private to core.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "kenka/scratch.hpp"
#include "kenka/wear_record.hpp"
#include "kenka/world.hpp"

namespace kenka::detail {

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

// `Again`: a second round in the same substep, after the lines were projected once more; it
// lays no wear (the first round counted the substep's slide) and counts no contacts.
enum class ContactPass { First, Again };

struct BroadphaseCache;  // broadphase.hpp: the broad phase's trees
struct JointWork;        // joint_projection.cpp: the chains and contacts of the joint step
void free_scratch(BroadphaseCache* p);
void free_scratch(JointWork* p);

// What a pass over the lines leaves for keeping the hooks (contact/hooks.hpp).
struct HookPass {
  std::vector<Hook> before;           // the hooks as the substep began
  std::vector<std::uint8_t> matched;  // per hook: met by a crossing this substep
  std::vector<Hook> fresh;            // crossings met this substep that no hook held
};

// The contacts' scratch, kept by the step's workspace: the broad phase's trees (the whole
// world's stays as it was for the next substep), the hooks' pass, the joint step's systems, and
// apply_wear's stretches of spots.
struct ContactWork {
  ScratchPtr<BroadphaseCache> broadphase;
  HookPass hooks;
  ScratchPtr<JointWork> joint;
  std::vector<WearSpot> wear_old, wear_stretch;
};

}  // namespace kenka::detail
