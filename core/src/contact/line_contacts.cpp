// Contacts between fliers (issue #4): every line, tail and remnant segment is a capsule and
// every kite a thin box, in FCL broad-phase managers (a dynamic AABB tree per flier, the trees
// met pairwise) updated each substep; FCL's narrow phase gives the kites' contacts, the segments' closest points come
// from kenka/segment_distance.hpp (checked against FCL's capsule distance in the tests).
//
// Line on line: where two segments cross (the closest points of their infinite lines lie on
// both), the signed distance along the common normal t_a x t_b must keep the side the lines
// had when they first met (a `Hook` in the state) and at least the sum of their radii: so a
// line pulled across another under tension stays hooked and slides along it, and a fast line
// cannot pass through another between two substeps, whatever it moved. Elsewhere (ends,
// parallel runs) the closest points are pushed apart to the sum of the radii. Corrections are
// position-level and shared by the four nodes by their barycentric weights and inverse masses
// (as edge-edge contacts in position-based dynamics: Mueller et al., "Position Based Dynamics",
// 2007). Friction: the tangential slide of the contact during the substep is undone up to mu
// times the normal correction (Mueller, Macklin et al., "Detailed Rigid Body Simulation with
// Extended Position Based Dynamics", 2020). The normal force, for the wear, is the larger of the
// correction's multiplier over h^2 and the pull of the lines' tensions where they bend round
// each other.
//
// Kites: a kite's box against another flier's segment or kite, FCL's deepest contact each
// substep, pushed apart through the kite's effective mass (a held kite does not move: it pushes
// like a wall) and the segment's barycentric inverse masses, with Coulomb friction as above.
//
// Wear (Archard): V = K F_n s / H on each line of a line-line contact, K from the other line's
// abrasiveness, laid uniformly over the stretch of the line's own material that passed through
// the contact during the substep, or over the other line's diameter when that is shorter (a
// line held still wears at one spot).
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <tuple>

#include "contact/contact_stages.hpp"
#include "flier/flier_stages.hpp"
#include "kenka/segment_distance.hpp"
#include "platform/wide_kernels.hpp"

namespace kenka::detail {

namespace {

// What one broad-phase object is.
struct Ref {
  int flier = 0;
  int chain = 0;  // scratch slot: 0 line, 1 + t tail, 1 + tails the remnant; -1 the kite
  int segment = 0;
};

bool is_line(const FlierState& f, int slot) {
  return slot == 0 || slot == static_cast<int>(1 + f.tails.size());
}

double radius_of(const Model& m, const FlierState& f, int flier, int slot) {
  if (is_line(f, slot)) return 0.5 * m.fliers[flier].line.width_m;
  return 0.25 * m.fliers[flier].tails[slot - 1].width_m;  // a ribbon twists: a quarter of its width
}

// The kite as a box around its outline in the body frame (sail plane x-y, normal z).
void kite_box(const KiteModel& km, double thickness, Vec3& centre_body, Vec3& size) {
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (const auto& p : km.outline_body) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  centre_body = 0.5 * (lo + hi);
  size = (hi - lo).cwiseMax(Vec3::Constant(thickness));
  size.z() = thickness;
}

// The kite's box and its pose in the world.
fcl::Boxd kite_shape(const KiteModel& km, const KiteBodyState& kite, double thickness, fcl::Transform3d& pose) {
  Vec3 centre, size;
  kite_box(km, thickness, centre, size);
  pose = fcl::Transform3d::Identity();
  pose.linear() = kite.q.toRotationMatrix();
  pose.translation() = kite.x + kite.q * centre;
  return fcl::Boxd(size);
}

// A leaf's world box set directly, to the very numbers FCL gives a Box of that size placed there
// (Box::computeLocalAABB's half sides, then CollisionObject::computeAABB's translation of them):
// without the box's bounds, radius and transform worked out each time for a shape that nothing
// else reads.
void set_box(fcl::AABBd& box, const Vec3& lo, const Vec3& hi) {
  const Vec3 half = 0.5 * (hi - lo), centre = 0.5 * (lo + hi);
  box.min_ = -half;
  box.min_ += centre;
  box.max_ = half;
  box.max_ += centre;
}

// The chains (and kites) of a substep's broad phase in order, each with its segments' margin.
struct Span {
  int flier = 0;
  int chain = 0;  // as in Ref
  int segments = 0;
  double margin_m = 0.0;
};

using TreeNode = fcl::detail::NodeBase<fcl::AABBd>;

struct Broadphase {
  std::vector<Span> spans;  // what the objects below were made for (margins aside)
  std::vector<Ref> refs;
  std::shared_ptr<fcl::CollisionGeometryd> shape;  // a unit box for all: the objects' shapes are never read
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  // One tree per flier (in the order of refs), the trees met pairwise: a flier's own segments
  // overlap their neighbours', and one tree of all had spent most of its search on those pairs,
  // which are of no interest.
  std::vector<std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd>> managers;
  // Each ref's leaf box in its tree, and every tree's inner nodes children first: the trees are
  // refitted here (see refit below).
  std::vector<fcl::AABBd*> leaf_box;
  std::vector<TreeNode*> inner;
  std::vector<std::tuple<int, int>> pairs;
};

// The leaves' boxes and the inner nodes of `root`'s tree, each inner node after its children.
void index_tree(TreeNode* root, Broadphase& bp) {
  std::vector<std::pair<TreeNode*, bool>> stack{{root, false}};
  while (!stack.empty()) {
    auto [node, children_done] = stack.back();
    stack.pop_back();
    if (node->isLeaf()) {
      const auto* object = static_cast<fcl::CollisionObjectd*>(node->data);
      bp.leaf_box[static_cast<std::size_t>(reinterpret_cast<std::intptr_t>(object->getUserData()))] = &node->bv;
    } else if (children_done) {
      bp.inner.push_back(node);
    } else {
      stack.push_back({node, true});
      stack.push_back({node->children[1], false});
      stack.push_back({node->children[0], false});
    }
  }
}

// What FCL's DynamicAABBTreeCollisionManager::update() does once the leaves' boxes are set (a
// refit, each inner node the union of its children, AABB::operator+), without its walk of an
// unordered map to copy each object's box to its leaf and a walk of the tree for its height:
// those, with the calls into the library for each box, had been as much as the search for the
// pairs (16 fliers, 110 s: 2.9 s of update against 2.7 s of collide). The tree is never
// rebalanced: FCL's update would not either (a refit keeps the height it was built with).
void refit(const Broadphase& bp) {
  for (TreeNode* node : bp.inner) {
    const fcl::AABBd &a = node->children[0]->bv, &b = node->children[1]->bv;
    node->bv.min_ = a.min_.cwiseMin(b.min_);
    node->bv.max_ = a.max_.cwiseMax(b.max_);
  }
}

bool collect_pair(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto* bp = static_cast<Broadphase*>(data);
  const int i = static_cast<int>(reinterpret_cast<std::intptr_t>(o1->getUserData()));
  const int j = static_cast<int>(reinterpret_cast<std::intptr_t>(o2->getUserData()));
  if (bp->refs[i].flier != bp->refs[j].flier) bp->pairs.emplace_back(std::min(i, j), std::max(i, j));
  return false;  // keep going
}

fcl::Transform3d capsule_pose(const Vec3& a, const Vec3& b) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = 0.5 * (a + b);
  const Vec3 d = b - a;
  if (d.norm() > 1e-12) tf.linear() = Quat::FromTwoVectors(Vec3::UnitZ(), d).toRotationMatrix();
  return tf;
}

// Moves the four nodes of a segment-segment contact apart by `delta` along n (b's way) and
// returns the multiplier lambda (delta / W).
struct Contact4 {
  Vec3* x[4];
  double w[4];  // inverse mass times barycentric weight^2 terms are built from these
  double c[4];  // barycentric weights: a0, a1 (sign -1) and b0, b1 (sign +1)
};
double push(Contact4& q, const Vec3& n, double delta) {
  double W = 0.0;
  for (int i = 0; i < 4; ++i) W += q.c[i] * q.c[i] * q.w[i];
  if (W <= 0.0) return 0.0;
  const double lambda = delta / W;
  for (int i = 0; i < 4; ++i) {
    const double sign = i < 2 ? -1.0 : 1.0;
    *q.x[i] += sign * lambda * q.c[i] * q.w[i] * n;
  }
  return lambda;
}

// The force a line's tension puts on a contact where it bends round it: at the node nearest the
// contact, T_j e_j - T_(j-1) e_(j-1) (the change of the pull along the line), along n. This is
// the statics of a line over a peg; the position correction alone sees only what one substep's
// motion pushed in.
double bend_force(const ChainState& c, int seg, double t, const Vec3& n) {
  const int j = t < 0.5 ? seg : seg + 1;
  if (j <= 0 || j >= c.segments() || static_cast<int>(c.tension_n.size()) < c.segments()) return 0.0;
  const Vec3 e_out = (c.x[j + 1] - c.x[j]).normalized(), e_in = (c.x[j] - c.x[j - 1]).normalized();
  const Vec3 f = std::max(0.0, c.tension_n[j]) * e_out - std::max(0.0, c.tension_n[j - 1]) * e_in;
  return std::abs(f.dot(n));
}

double material_at(const ChainState& c, int seg, double t) {
  return c.material_m[seg] + t * (c.material_m[seg + 1] - c.material_m[seg]);
}

constexpr double kOverlap = 0.05;  // a crossing at a node belongs to both segments
constexpr double kMatch_m = 0.5;   // a crossing within this of a hook, along both lines, is that hook's

bool segments_cross(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1, double& t, double& u) {
  return line_parameters(a0, a1, b0, b1, t, u) && t >= -kOverlap && t <= 1.0 + kOverlap && u >= -kOverlap &&
         u <= 1.0 + kOverlap;
}

// A kite contact found deep (a line lying on the ground under a kite that lies there too, a
// kite that fell onto a line) is pushed out over several substeps, at most this fast: a
// position correction is a velocity of depth / h, and a few centimetres in a substep of 0.1 ms
// would throw the line at hundreds of metres a second. A kite's fastest dive, for the scale.
constexpr double kMaxPushSpeed_m_s = 10.0;

// One side of a kite contact: a kite (immovable when held) or a segment of a line or tail,
// moved by position corrections through its inverse masses (as in section 2).
struct Body {
  // a kite
  const KiteModel* km = nullptr;
  KiteBodyState* kite = nullptr;
  KiteScratch* ks = nullptr;
  bool held = false;
  // or a segment, at parameter tt
  Vec3* a = nullptr;
  Vec3* b = nullptr;
  double w0 = 0.0, w1 = 0.0, tt = 0.0;
  Vec3 a_before = Vec3::Zero(), b_before = Vec3::Zero();
  // The pose when FCL was asked: its contact points are where the material was then.
  Vec3 x_asked = Vec3::Zero();
  Quat q_asked = Quat::Identity();
  Vec3 a_asked = Vec3::Zero(), b_asked = Vec3::Zero();

  // Where the material point that was at p when asked is now, and where it was at the start of
  // the substep.
  Vec3 point(const Vec3& p) const {
    if (!kite) return (1.0 - tt) * *a + tt * *b;
    return kite->x + kite->q * (q_asked.conjugate() * (p - x_asked));
  }
  Vec3 point_asked(const Vec3& p) const { return kite ? p : (1.0 - tt) * a_asked + tt * b_asked; }
  Vec3 point_before(const Vec3& p) const {
    if (!kite) return (1.0 - tt) * a_before + tt * b_before;
    return ks->x_prev + ks->q_prev * (q_asked.conjugate() * (p - x_asked));
  }
};

Body kite_body(const Model& model, State& state, std::vector<FlierScratch>& scratch, int flier) {
  Body k;
  k.km = &model.fliers[flier].kite;
  k.kite = &state.fliers[flier].kite;
  k.ks = &scratch[flier].kite;
  k.held = model.fliers[flier].kite_held || k.ks->inv_mass <= 0.0;
  k.x_asked = k.kite->x;
  k.q_asked = k.kite->q;
  return k;
}

Body segment_body(ChainState& c, const ChainScratch& cs, int seg, const Vec3& p) {
  Body s;
  s.a = &c.x[seg];
  s.b = &c.x[seg + 1];
  s.w0 = cs.inv_mass[seg];
  s.w1 = cs.inv_mass[seg + 1];
  const Vec3 d = *s.b - *s.a;
  s.tt = std::clamp((p - *s.a).dot(d) / std::max(d.squaredNorm(), 1e-12), 0.0, 1.0);
  s.a_before = cs.x_prev[seg];
  s.b_before = cs.x_prev[seg + 1];
  s.a_asked = *s.a;
  s.b_asked = *s.b;
  return s;
}

// How far a unit push along n at p moves the body there (its generalised inverse mass).
double weight(const Body& body, const Vec3& p, const Vec3& n) {
  if (body.kite) {
    if (body.held) return 0.0;
    const Vec3 rn = (p - body.kite->x).cross(n);
    return body.ks->inv_mass + rn.dot(body.ks->inv_inertia_world * rn);
  }
  return (1.0 - body.tt) * (1.0 - body.tt) * body.w0 + body.tt * body.tt * body.w1;
}

// Moves the body at p by the multiplier lambda along n.
void move(Body& body, const Vec3& p, const Vec3& n, double lambda) {
  if (body.kite) {
    if (!body.held) apply_kite_correction(*body.km, *body.kite, *body.ks, p - body.kite->x, lambda * n);
    return;
  }
  *body.a += lambda * (1.0 - body.tt) * body.w0 * n;
  *body.b += lambda * body.tt * body.w1 * n;
}

// Pushes two bodies apart at p by what is left of `depth_asked` along n (from `first` toward `second`), then undoes
// their relative slide there within the friction cone (as in section 2).
void push_apart(Body& first, Body& second, const Vec3& p, const Vec3& n, double depth_asked, double friction,
                double max_push_m) {
  // What is left of the depth after the corrections already made at other points, and no more
  // than max_push_m of it in one substep.
  const double depth = std::min(
      max_push_m,
      depth_asked - ((second.point(p) - second.point_asked(p)) - (first.point(p) - first.point_asked(p))).dot(n));
  if (depth <= 0.0) return;
  const double W = weight(first, p, n) + weight(second, p, n);
  if (W <= 0.0) return;
  const double lambda = depth / W;
  move(first, p, n, -lambda);
  move(second, p, n, lambda);
  Vec3 slide = (second.point(p) - second.point_before(p)) - (first.point(p) - first.point_before(p));
  slide -= slide.dot(n) * n;
  const double slide_m = slide.norm();
  if (slide_m <= 1e-12) return;
  const Vec3 t = slide / slide_m;
  const double Wt = weight(first, p, t) + weight(second, p, t);
  if (Wt <= 0.0) return;
  const double lambda_t = std::min(slide_m / Wt, friction * lambda);
  move(first, p, t, lambda_t);
  move(second, p, t, -lambda_t);
}

}  // namespace

// The broad phase's trees, kept by the workspace: the whole world's, and those of the last few
// sets of fliers that touched alone (a retry, the contacts' extra rounds), the least recently
// used given up first; and the spans of this substep's objects.
struct BroadphaseCache {
  Broadphase all;
  std::array<Broadphase, 3> some;
  std::array<std::vector<std::uint8_t>, 3> some_fliers;
  std::array<std::uint64_t, 3> some_used{};
  std::uint64_t uses = 0;
  std::vector<Span> spans;
};
void free_scratch(BroadphaseCache* p) {
  delete p;
}

KENKA_CHAIN_CLONES void line_contacts(const Model& model, State& state, std::vector<FlierScratch>& scratch, double h,
                                      ContactStats& stats, ContactWork& work, ContactPass pass,
                                      const std::vector<std::uint8_t>* active) {
  const bool first_pass = pass == ContactPass::First;
  const ContactModel& cm = model.contacts;
  if (first_pass) std::fill(stats.moved.begin(), stats.moved.end(), 0);
  const std::size_t fliers = state.fliers.size();
  const auto is_active = [&](int i) { return !active || (*active)[i]; };
  // Some fliers alone (a retry, the contacts' extra rounds) have trees of their own, the most
  // recently used kept: the whole world's stays as it was for the next substep, and a tree
  // rebuilt for every change of fliers cost more than the pairs it found.
  BroadphaseCache& cache = work.broadphase.get();
  std::array<Broadphase, 3>& bp_some = cache.some;
  std::array<std::vector<std::uint8_t>, 3>& bp_some_fliers = cache.some_fliers;
  std::array<std::uint64_t, 3>& bp_some_used = cache.some_used;
  Broadphase* chosen = &cache.all;
  if (active) {
    std::size_t slot = 0;
    for (std::size_t k = 0; k < bp_some.size(); ++k) {
      if (bp_some_fliers[k] == *active) {
        slot = k;
        break;
      }
      if (bp_some_used[k] < bp_some_used[slot]) slot = k;
    }
    bp_some_fliers[slot] = *active;
    bp_some_used[slot] = ++cache.uses;
    chosen = &bp_some[slot];
  }
  Broadphase& bp = *chosen;
  // 1. this substep's objects: how far each chain moved sets its margin, so that pairs that
  // could meet before the next substep are found (a pair's margins add up to twice what its
  // two chains moved). Each chain its own: one jerked line's margin, up to 2 m, given to every
  // segment had made most of them overlap their neighbours'. A kite takes its flier's largest.
  std::vector<Span>& spans = cache.spans;
  spans.clear();
  const auto margin_of = [](double moved_m) { return std::min(2.0 * moved_m, 2.0) + 0.01; };
  for (std::size_t i = 0; i < state.fliers.size(); ++i) {
    const FlierState& f = state.fliers[i];
    // A flier gone non-finite touches nothing: the step puts it back after the substeps.
    if (!is_active(static_cast<int>(i)) || !flier_finite(f)) continue;
    const int slots = static_cast<int>(2 + f.tails.size());
    double flier_moved = 0.0;
    for (int slot = 0; slot < slots; ++slot) {
      const ChainState* c = chain_of(f, slot);
      if (!c) continue;
      const ChainScratch& cs = scratch[i].chains[slot];
      // The largest squared move, then its root: the same number as the largest root.
      double moved_sq = 0.0;
      for (std::size_t j = 0; j < c->x.size(); ++j)
        moved_sq = std::max(moved_sq, (c->x[j] - cs.x_prev[j]).squaredNorm());
      const double moved = std::sqrt(moved_sq);
      flier_moved = std::max(flier_moved, moved);
      if (c->segments() > 0) spans.push_back({static_cast<int>(i), slot, c->segments(), margin_of(moved)});
    }
    spans.push_back({static_cast<int>(i), -1, 1, margin_of(flier_moved)});
  }
  const bool same = spans.size() == bp.spans.size() &&
                    std::equal(spans.begin(), spans.end(), bp.spans.begin(), [](const Span& a, const Span& b) {
                      return a.flier == b.flier && a.chain == b.chain && a.segments == b.segments;
                    });
  if (!same) {
    bp.spans = spans;
    bp.refs.clear();
    for (const Span& sp : spans) {
      for (int seg = 0; seg < sp.segments; ++seg) bp.refs.push_back({sp.flier, sp.chain, sp.chain < 0 ? 0 : seg});
    }
    bp.managers.clear();
    bp.objects.clear();
    bp.inner.clear();
    bp.leaf_box.assign(bp.refs.size(), nullptr);
    if (!bp.shape) bp.shape = std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0);
    std::vector<fcl::CollisionObjectd*> raw;
    for (std::size_t r = 0; r < bp.refs.size(); ++r) {
      bp.objects.push_back(std::make_unique<fcl::CollisionObjectd>(bp.shape));
      bp.objects.back()->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(r)));
      raw.push_back(bp.objects.back().get());
      if (r + 1 == bp.refs.size() || bp.refs[r + 1].flier != bp.refs[r].flier) {
        bp.managers.push_back(std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>());
        // Refitted each substep, not rebalanced: a chain's segments stay each other's
        // neighbours, so the tree built here stays a good one, and a refit keeps its height (no
        // rebuild is ever called for). FCL's default takes ten leaves out and puts them back
        // each update, which cost a tenth of the contacts stage of the standard match (paired
        // runs, bench/RESULTS.md) and found the same pairs.
        bp.managers.back()->tree_incremental_balance_pass = 0;
        bp.managers.back()->registerObjects(raw);
        bp.managers.back()->setup();
        index_tree(bp.managers.back()->getTree().getRoot(), bp);
        raw.clear();
      }
    }
  }
  // The tree holds each capsule's and each kite box's world bounding box, grown by the margin,
  // as an axis-aligned box: FCL bounds a rotated shape by its bounding sphere's cube (for a
  // segment along a diagonal several times the volume, so several times the candidate pairs),
  // and finding the capsule's rotation cost as much as the rest of the update. The narrow phase
  // still meets the capsules and boxes themselves. A chain at a time: its radius, margin and
  // swept boxes looked up once, not for each segment.
  std::size_t r = 0;
  for (const Span& sp : spans) {
    const FlierState& f = state.fliers[sp.flier];
    std::vector<std::vector<SweptBox>>& swept = stats.swept[sp.flier];
    const std::size_t slot = static_cast<std::size_t>(sp.chain + 1);
    if (swept.size() <= slot) swept.resize(slot + 1);
    std::vector<SweptBox>& boxes = swept[slot];
    if (sp.chain < 0) {
      Vec3 centre, size;
      kite_box(model.fliers[sp.flier].kite, cm.kite_thickness_m, centre, size);
      const Mat3 rot = f.kite.q.toRotationMatrix();
      const Vec3 mid = f.kite.x + rot * centre;
      const Vec3 half = rot.cwiseAbs() * (0.5 * size) + Vec3::Constant(sp.margin_m);
      const Vec3 lo = mid - half, hi = mid + half;
      if (boxes.empty()) boxes.resize(1);
      boxes[0].grow(lo, hi);
      set_box(*bp.leaf_box[r++], lo, hi);
      continue;
    }
    const ChainState& c = *chain_of(f, sp.chain);
    const Vec3 grow = Vec3::Constant(radius_of(model, f, sp.flier, sp.chain) + sp.margin_m);
    const auto blocks = static_cast<std::size_t>((sp.segments + kSweptSegments - 1) / kSweptSegments);
    if (boxes.size() < blocks) boxes.resize(blocks);
    for (int seg = 0; seg < sp.segments; ++seg, ++r) {
      const Vec3& a = c.x[seg];
      const Vec3& b = c.x[seg + 1];
      const Vec3 lo = a.cwiseMin(b) - grow, hi = a.cwiseMax(b) + grow;
      boxes[static_cast<std::size_t>(seg / kSweptSegments)].grow(lo, hi);
      set_box(*bp.leaf_box[r], lo, hi);
    }
  }
  refit(bp);
  // 2. candidate pairs from different fliers, in a fixed order (the trees' own order depends
  // on their history; the results must not)
  bp.pairs.clear();
  for (std::size_t a = 0; a < bp.managers.size(); ++a) {
    for (std::size_t b = a + 1; b < bp.managers.size(); ++b)
      bp.managers[a]->collide(bp.managers[b].get(), &bp, collect_pair);
  }
  std::sort(bp.pairs.begin(), bp.pairs.end(), [&](const auto& p, const auto& q) {
    auto key = [&](int r) { return std::make_tuple(bp.refs[r].flier, bp.refs[r].chain, bp.refs[r].segment); };
    return std::make_tuple(key(std::get<0>(p)), key(std::get<1>(p))) <
           std::make_tuple(key(std::get<0>(q)), key(std::get<1>(q)));
  });
  for (const auto& [ra, rb] : bp.pairs) {
    const auto a = static_cast<std::size_t>(bp.refs[ra].flier), b = static_cast<std::size_t>(bp.refs[rb].flier);
    stats.near[a * fliers + b] = stats.near[b * fliers + a] = 1;
  }

  stats.touches.clear();
  std::vector<Hook>& hooks = state.contacts.hooks;
  // Where each crossing was at the start of the substep: the wear of this substep is laid
  // from there to where it is now (several segment pairs may hold one crossing).
  const std::vector<Hook> before = hooks;
  std::vector<std::uint8_t> matched(hooks.size(), 0);
  std::vector<Hook> fresh;
  for (const auto& [ra, rb] : bp.pairs) {
    Ref A = bp.refs[ra], B = bp.refs[rb];
    if (std::make_tuple(A.flier, A.chain) > std::make_tuple(B.flier, B.chain)) std::swap(A, B);
    if (A.chain < 0 || B.chain < 0) continue;  // kites below
    FlierState& fa = state.fliers[A.flier];
    FlierState& fb = state.fliers[B.flier];
    ChainState& ca = *chain_of(fa, A.chain);
    ChainState& cb = *chain_of(fb, B.chain);
    const ChainScratch& sa = scratch[A.flier].chains[A.chain];
    const ChainScratch& sb = scratch[B.flier].chains[B.chain];
    Vec3& a0 = ca.x[A.segment];
    Vec3& a1 = ca.x[A.segment + 1];
    Vec3& b0 = cb.x[B.segment];
    Vec3& b1 = cb.x[B.segment + 1];
    const double r_sum = radius_of(model, fa, A.flier, A.chain) + radius_of(model, fb, B.flier, B.chain);
    double t = 0.0, u = 0.0;
    const bool crossing = segments_cross(a0, a1, b0, b1, t, u);
    Vec3 n;
    double gap = 0.0;
    Hook* hook = nullptr;
    const Hook* then = nullptr;  // the hook as it was at the start of the substep
    if (crossing) {
      t = std::clamp(t, 0.0, 1.0);
      u = std::clamp(u, 0.0, 1.0);
      n = (a1 - a0).cross(b1 - b0).normalized();
      const double s_a = material_at(ca, A.segment, t), s_b = material_at(cb, B.segment, u);
      // The crossing's hook: the nearest tracked one of these two chains.
      for (std::size_t k = 0; k < hooks.size(); ++k) {
        Hook& hk = hooks[k];
        if (hk.flier_a == A.flier && hk.chain_a == A.chain && hk.flier_b == B.flier && hk.chain_b == B.chain &&
            std::abs(hk.s_a_m - s_a) < kMatch_m && std::abs(hk.s_b_m - s_b) < kMatch_m) {
          hook = &hk;
          then = &before[k];
          matched[k] = 1;
          break;
        }
      }
      const double s = ((b0 + u * (b1 - b0)) - (a0 + t * (a1 - a0))).dot(n);
      if (!hook) {
        for (Hook& hk : fresh) {
          if (hk.flier_a == A.flier && hk.chain_a == A.chain && hk.flier_b == B.flier && hk.chain_b == B.chain &&
              std::abs(hk.s_a_m - s_a) < kMatch_m && std::abs(hk.s_b_m - s_b) < kMatch_m) {
            hook = &hk;
          }
        }
      }
      if (!hook) {
        // A contact event when two lines meet that were not touching anywhere.
        const auto same_pair = [&](const Hook& hk) {
          return hk.flier_a == A.flier && hk.chain_a == A.chain && hk.flier_b == B.flier && hk.chain_b == B.chain;
        };
        const bool first =
            std::none_of(hooks.begin(), hooks.end(), same_pair) && std::none_of(fresh.begin(), fresh.end(), same_pair);
        fresh.push_back({A.flier, A.chain, B.flier, B.chain, s_a, s_b, s >= 0.0 ? 1 : -1, state.tick});
        hook = &fresh.back();
        if (first && is_line(fa, A.chain) && is_line(fb, B.chain)) {
          stats.new_contacts.push_back({state.tick, EventKind::Contact, A.flier, B.flier, (a0 + t * (a1 - a0)).z()});
        }
      }
      n *= hook->side;
      gap = hook->side * s;
    } else {
      const SegmentPair sp = closest_points(a0, a1, b0, b1);
      t = sp.t;
      u = sp.u;
      const Vec3 d = (b0 + u * (b1 - b0)) - (a0 + t * (a1 - a0));
      if (sp.distance >= r_sum || sp.distance < 1e-12) continue;
      n = d / sp.distance;
      gap = sp.distance;
    }
    if (gap >= r_sum) {
      if (hook) {
        hook->s_a_m = material_at(ca, A.segment, t);
        hook->s_b_m = material_at(cb, B.segment, u);
      }
      continue;
    }
    if (first_pass) ++stats.line_contacts[A.flier];
    Contact4 q{{&a0, &a1, &b0, &b1},
               {sa.inv_mass[A.segment], sa.inv_mass[A.segment + 1], sb.inv_mass[B.segment], sb.inv_mass[B.segment + 1]},
               {1.0 - t, t, 1.0 - u, u}};
    const double depth = r_sum - gap;
    const double lambda = push(q, n, depth);
    if (lambda <= 0.0) continue;
    stats.moved[A.flier] = stats.moved[B.flier] = 1;
    stats.touches.push_back({A.flier, A.chain, A.segment, t, B.flier, B.chain, B.segment, u, n, r_sum});
    // Friction: undo the contact's relative slide, within the cone.
    const Vec3 pa_prev = sa.x_prev[A.segment] + t * (sa.x_prev[A.segment + 1] - sa.x_prev[A.segment]);
    const Vec3 pb_prev = sb.x_prev[B.segment] + u * (sb.x_prev[B.segment + 1] - sb.x_prev[B.segment]);
    Vec3 slide = ((b0 + u * (b1 - b0)) - pb_prev) - ((a0 + t * (a1 - a0)) - pa_prev);
    slide -= slide.dot(n) * n;
    const double slide_m = slide.norm();
    double kept_m = slide_m;  // what still slides after friction
    if (slide_m > 1e-12) {
      const double mu = cm.line_friction;
      double W = 0.0;
      for (int i = 0; i < 4; ++i) W += q.c[i] * q.c[i] * q.w[i];
      const double undo_m = std::min(slide_m, mu * lambda * W);
      push(q, -slide / slide_m, undo_m);
      kept_m = slide_m - undo_m;
    }
    // The normal force: the larger of what the correction needed this substep and what the two
    // lines' tensions press with where they bend round each other.
    const double normal_n =
        std::max(lambda / (h * h), 0.5 * (bend_force(ca, A.segment, t, n) + bend_force(cb, B.segment, u, n)));
    // Archard wear on each line of a line-line contact.
    if (first_pass && is_line(fa, A.chain) && is_line(fb, B.chain) && kept_m > 0.0) {
      const double s_a = material_at(ca, A.segment, t), s_b = material_at(cb, B.segment, u);
      auto wear_line = [&](FlierState& victim, int victim_flier, const FlierModel& vm, const FlierModel& other,
                           int other_flier, double s_now, double s_then) {
        const double k = cm.wear_plain + other.line_abrasiveness * (cm.wear_abrasive - cm.wear_plain);
        const double volume = k * normal_n * kept_m / vm.line_hardness_pa;
        double lo = std::min(s_now, s_then), hi = std::max(s_now, s_then);
        const double spot = other.line.width_m;
        if (hi - lo < spot) {
          const double mid = 0.5 * (lo + hi);
          lo = mid - 0.5 * spot;
          hi = mid + 0.5 * spot;
        }
        stats.wear.push_back({victim_flier, lo, hi, volume, other_flier});
        (void)victim;
      };
      const double then_a = then ? then->s_a_m : s_a, then_b = then ? then->s_b_m : s_b;
      wear_line(fa, A.flier, model.fliers[A.flier], model.fliers[B.flier], B.flier, s_a, then_a);
      wear_line(fb, B.flier, model.fliers[B.flier], model.fliers[A.flier], A.flier, s_b, then_b);
    }
    if (hook) {
      hook->s_a_m = material_at(ca, A.segment, t);
      hook->s_b_m = material_at(cb, B.segment, u);
    }
    // What is left of the overlap, for the report.
    double left = 0.0;
    if (crossing) {
      left = r_sum - ((b0 + u * (b1 - b0)) - (a0 + t * (a1 - a0))).dot(n);
    } else {
      left = r_sum - closest_points(a0, a1, b0, b1).distance;
    }
    stats.max_penetration_m[A.flier] = std::max(stats.max_penetration_m[A.flier], left);
  }

  // 3. kites: against the other fliers' segments and kites (FCL's narrow phase)
  for (const auto& [ra, rb] : bp.pairs) {
    const Ref A = bp.refs[ra], B = bp.refs[rb];
    if (A.chain >= 0 && B.chain >= 0) continue;
    const Ref& K = A.chain < 0 ? A : B;
    const Ref& O = A.chain < 0 ? B : A;
    Body kite = kite_body(model, state, scratch, K.flier);
    fcl::Transform3d tk;
    const fcl::Boxd box = kite_shape(*kite.km, *kite.kite, cm.kite_thickness_m, tk);
    fcl::CollisionRequestd request(O.chain >= 0 ? 1 : 4, true);
    fcl::CollisionResultd result;
    Body other;
    if (O.chain >= 0) {
      FlierState& fo = state.fliers[O.flier];
      ChainState& c = *chain_of(fo, O.chain);
      const Vec3& a = c.x[O.segment];
      const Vec3& b = c.x[O.segment + 1];
      const fcl::Capsuled cap(radius_of(model, fo, O.flier, O.chain), std::max((b - a).norm(), 1e-6));
      fcl::collide(&box, tk, &cap, capsule_pose(a, b), request, result);
      if (!result.isCollision()) continue;
      other = segment_body(c, scratch[O.flier].chains[O.chain], O.segment, result.getContact(0).pos);
    } else {
      other = kite_body(model, state, scratch, O.flier);
      fcl::Transform3d t2;
      const fcl::Boxd box2 = kite_shape(*other.km, *other.kite, cm.kite_thickness_m, t2);
      fcl::collide(&box, tk, &box2, t2, request, result);
      if (!result.isCollision()) continue;
    }
    // Kite on kite: FCL's contact points of the two boxes (a sail lying on a sail touches at
    // several; one point alone would let it rock), each corrected in turn.
    for (std::size_t c = 0; c < result.numContacts(); ++c) {
      const fcl::Contactd& ct = result.getContact(c);
      if (!(ct.penetration_depth > 0.0)) continue;
      if (first_pass) ++stats.kite_contacts[K.flier];
      stats.moved[K.flier] = stats.moved[O.flier] = 1;
      push_apart(kite, other, ct.pos, ct.normal.normalized(), ct.penetration_depth, cm.kite_friction,
                 kMaxPushSpeed_m_s * h);
    }
  }

  // 4. hooks: keep those met this substep or still close, add the new ones, in a fixed order.
  // A hook not met this substep is kept while its two segments still cross (seen along the
  // normal) within the release distance of each other (a strong push can part them for a
  // substep or two); lines that lie side by side no longer cross, and their hooks go. Two hooks
  // of one crossing (within kMatch_m along both lines) become one, the one met this substep
  // first: the count stays that of the crossings, however long lines lie tangled.
  struct Kept {
    Hook hook;
    int rank;  // 0 met this substep (or not this retry's to touch), 1 new, 2 kept unmet
  };
  std::vector<Kept> kept;
  for (std::size_t k = 0; k < hooks.size(); ++k) {
    const Hook& hk = hooks[k];
    if (matched[k] || !is_active(hk.flier_a) || !is_active(hk.flier_b)) {
      kept.push_back({hk, 0});
      continue;
    }
    const ChainState* ca = chain_of(state.fliers[hk.flier_a], hk.chain_a);
    const ChainState* cb = chain_of(state.fliers[hk.flier_b], hk.chain_b);
    if (!ca || !cb) continue;
    const int ia = segment_at(*ca, hk.s_a_m), ib = segment_at(*cb, hk.s_b_m);
    if (ia == ca->segments() || ib == cb->segments()) continue;
    const Vec3 &a0 = ca->x[ia], &a1 = ca->x[ia + 1], &b0 = cb->x[ib], &b1 = cb->x[ib + 1];
    double t = 0.0, u = 0.0;
    if (segments_cross(a0, a1, b0, b1, t, u) && closest_points(a0, a1, b0, b1).distance < cm.hook_release_m) {
      kept.push_back({hk, 2});
    }
  }
  for (const Hook& hk : fresh) kept.push_back({hk, 1});
  auto same_chains = [](const Hook& a, const Hook& b) {
    return a.flier_a == b.flier_a && a.chain_a == b.chain_a && a.flier_b == b.flier_b && a.chain_b == b.chain_b;
  };
  // By chains, then rank, then place: each crossing's best hook comes first and stays.
  std::sort(kept.begin(), kept.end(), [](const Kept& a, const Kept& b) {
    return std::make_tuple(a.hook.flier_a, a.hook.chain_a, a.hook.flier_b, a.hook.chain_b, a.rank, a.hook.s_a_m,
                           a.hook.s_b_m) < std::make_tuple(b.hook.flier_a, b.hook.chain_a, b.hook.flier_b,
                                                           b.hook.chain_b, b.rank, b.hook.s_a_m, b.hook.s_b_m);
  });
  std::vector<Hook> unique;
  std::size_t pair_start = 0;  // where this chain pair's hooks begin in `unique`
  for (const Kept& k : kept) {
    if (pair_start < unique.size() && !same_chains(unique[pair_start], k.hook)) pair_start = unique.size();
    bool duplicate = false;
    for (std::size_t q = pair_start; q < unique.size() && !duplicate; ++q) {
      duplicate =
          std::abs(unique[q].s_a_m - k.hook.s_a_m) < kMatch_m && std::abs(unique[q].s_b_m - k.hook.s_b_m) < kMatch_m;
    }
    if (!duplicate) unique.push_back(k.hook);
  }
  std::sort(unique.begin(), unique.end(), [](const Hook& a, const Hook& b) {
    return std::make_tuple(a.flier_a, a.chain_a, a.flier_b, a.chain_b, a.s_a_m) <
           std::make_tuple(b.flier_a, b.chain_a, b.flier_b, b.chain_b, b.s_a_m);
  });
  hooks = std::move(unique);
}

void apply_wear(const Model& model, State& state, const std::vector<WearDeposit>& deposits, ContactWork& work) {
  const double bin_m = model.contacts.wear_bin_m;
  for (const WearDeposit& d : deposits) {
    if (!(d.volume_m3 > 0.0)) continue;
    WearRecord& record = state.fliers[d.flier].wear;
    const auto b0 = static_cast<std::int64_t>(std::floor(d.lo_m / bin_m));
    const auto b1 = static_cast<std::int64_t>(std::floor(d.hi_m / bin_m));
    const double span = std::max(d.hi_m - d.lo_m, 1e-12);
    // The deposit's stretch rebuilt beside the record and put in at once (a line let out through
    // a contact lays hundreds of millimetre spots a substep on a record of tens of thousands).
    std::vector<WearSpot>&old = work.wear_old, &stretch = work.wear_stretch;
    record.spots_in(b0, b1, old);
    stretch.clear();
    auto old_spot = old.cbegin();
    const auto hi = old.cend();
    for (std::int64_t b = b0; b <= b1; ++b) {
      const bool present = old_spot != hi && old_spot->bin == b;
      const double overlap = std::min(d.hi_m, (b + 1) * bin_m) - std::max(d.lo_m, b * bin_m);
      if (overlap <= 0.0 && b0 != b1) {
        if (present) stretch.push_back(*old_spot++);
        continue;
      }
      const double share = b0 == b1 ? d.volume_m3 : d.volume_m3 * overlap / span;
      WearSpot spot = present ? *old_spot++ : WearSpot{b, 0.0, d.cutter};
      spot.worn_m3 += share;
      spot.last_cutter = d.cutter;
      stretch.push_back(spot);
    }
    record.replace(b0, b1, stretch);
  }
}

}  // namespace kenka::detail
