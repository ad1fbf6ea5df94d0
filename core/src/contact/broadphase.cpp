#include "contact/broadphase.hpp"

#include <fcl/geometry/shape/box.h>

#include <algorithm>
#include <cmath>

#include "flier/flier_stages.hpp"
#include "platform/wide_kernels.hpp"

namespace kenka::detail {

namespace {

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

}  // namespace

void free_scratch(BroadphaseCache* p) {
  delete p;
}

KENKA_CHAIN_CLONES Broadphase& broad_phase(const Model& model, const State& state,
                                           const std::vector<FlierScratch>& scratch, ContactStats& stats,
                                           ContactWork& work, const std::vector<std::uint8_t>* active) {
  const ContactModel& cm = model.contacts;
  const std::size_t fliers = state.fliers.size();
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
    // A flier gone non-finite, or thrown out of the world, touches nothing: the step puts it back
    // after the substeps.
    if (!is_active(active, static_cast<int>(i)) || !flier_finite(f) || !flier_in_world(f, model.world_limit_m))
      continue;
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
        // rebuild is ever called for). FCL's default rebalancing (ten leaves out and back in
        // each update) finds the same pairs at a cost (bench/RESULTS.md).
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

  return bp;
}

}  // namespace kenka::detail
