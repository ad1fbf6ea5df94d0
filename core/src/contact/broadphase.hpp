// The broad phase (FCL): every line, tail and remnant segment and every kite a box in a dynamic
// AABB tree per flier, the trees met pairwise, refitted each substep; the candidate pairs of
// different fliers in a fixed order. Private to core.
#pragma once

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>

#include <array>
#include <cstdint>
#include <memory>
#include <tuple>
#include <vector>

#include "contact/contact_geometry.hpp"
#include "contact/contact_stats.hpp"
#include "flier/flier_scratch.hpp"
#include "kenka/world.hpp"

namespace kenka::detail {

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

// This substep's candidate pairs for the fliers in `active` (null: all), in the tree kept for that
// set of fliers: each chain's segments boxed with a margin of what the chain moved, the pairs of
// different fliers sorted by (flier, chain, segment); marks stats.near and grows stats.swept.
Broadphase& broad_phase(const Model& model, const State& state, const std::vector<FlierScratch>& scratch,
                        ContactStats& stats, ContactWork& work, const std::vector<std::uint8_t>* active);

}  // namespace kenka::detail
