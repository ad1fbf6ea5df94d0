// Where two lines cross as seen from above, for the fighter bot (bots.cpp): a flier looking up
// sees one line pass over the other and how far apart they are there in height.
#pragma once

#include <vector>

#include "kenka/math.hpp"

namespace kenka::detail {

struct LineCrossing {
  bool found = false;
  double gap_m = 1e30;  // |height of a - height of b| at the crossing
  double dz_m = 0.0;    // height of a - height of b there
};

// Of the places where a segment of polyline `a` crosses one of `b` in the ground plane (x, y),
// the one where the two are closest in height; the first such in the order (segment of a,
// segment of b) where several are as close. Segments of a and b whose boxes (in x, y) lie apart
// are not compared: at the lines' crossings only are they worked out.
LineCrossing closest_crossing(const std::vector<Vec3>& a, const std::vector<Vec3>& b);

// The same by comparing every segment of a with every one of b: the reference for the test.
LineCrossing closest_crossing_all_pairs(const std::vector<Vec3>& a, const std::vector<Vec3>& b);

}  // namespace kenka::detail
