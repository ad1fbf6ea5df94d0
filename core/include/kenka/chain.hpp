// Lines and tails: mass-spring chains (paper, section 3.4, equation 3) held inextensible by
// fast projection (Goldenthal et al. 2007). Node 0 is the chain's first end (the hand for a
// line, the kite's trailing edge for a tail); the line's last node is the kite's bridle.
#pragma once

#include <vector>

#include "kenka/math.hpp"

namespace kenka {

enum class ChainDrag {
  Cylinder,  // a line: cross-flow drag on the flow normal to each segment
  Ribbon,    // a tail: a thin plate's normal force by angle, plus skin friction
};

// The material of a chain: immutable during a match.
struct ChainMaterial {
  ChainDrag drag = ChainDrag::Cylinder;
  double width_m = 0.0;            // diameter of a line, width of a ribbon
  double mass_per_m = 0.0;         // kg/m
  double axial_stiffness_n = 0.0;  // E A; the spring of eq. (3) is k_s = E A / l, capped for stability
  double damping_ratio = 0.1;      // k_d of eq. (3) as a fraction of critical damping
  double breaking_load_n = 0.0;    // informative for now; cutting comes with the fight
};

// The changing part of a chain. Copyable: a snapshot is a copy.
struct ChainState {
  std::vector<Vec3> x;             // node positions
  std::vector<Vec3> v;             // node velocities
  std::vector<double> rest_m;      // rest length of segment i (nodes i, i+1)
  std::vector<double> material_m;  // material coordinate of each node: distance from the far end
  std::vector<double> tension_n;   // tension of each segment at the end of the last step

  int segments() const { return static_cast<int>(rest_m.size()); }
  double length_m() const;
};

// A straight chain from a to b in `segments` equal pieces, at rest.
ChainState make_straight_chain(const Vec3& a, const Vec3& b, double rest_length_m, int segments);

// Largest |stretched length / rest length - 1| over the segments (compression not counted:
// a line may go slack).
double max_strain(const ChainState& chain);

}  // namespace kenka
