#include "contact/line_crossing.hpp"

#include <algorithm>
#include <cmath>

namespace kenka::detail {

namespace {

// Segment p0 + t r (of a) against q0 + u e (of b) in x, y: both parameters in [0, 1] and the two
// not parallel. Kept to one formula so that both searches decide every pair alike.
struct Pair {
  double t, u;
  bool crosses;
};
inline Pair cross(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const double rx = p1.x() - p0.x(), ry = p1.y() - p0.y();
  const double ex = q1.x() - q0.x(), ey = q1.y() - q0.y();
  const double den = rx * ey - ry * ex;
  const double wx = q0.x() - p0.x(), wy = q0.y() - p0.y();
  const double t = (wx * ey - wy * ex) / den, u = (wx * ry - wy * rx) / den;
  const bool crosses = !(std::abs(den) < 1e-12) && !(t < 0.0) && !(t > 1.0) && !(u < 0.0) && !(u > 1.0);
  return {t, u, crosses};
}

inline void consider(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1, LineCrossing& best) {
  const Pair p = cross(p0, p1, q0, q1);
  if (!p.crosses) return;
  const double z_a = p0.z() + p.t * (p1.z() - p0.z());
  const double z_b = q0.z() + p.u * (q1.z() - q0.z());
  if (std::abs(z_a - z_b) < best.gap_m) {
    best.gap_m = std::abs(z_a - z_b);
    best.dz_m = z_a - z_b;
    best.found = true;
  }
}

// A box in x, y, grown by a micrometre so that a crossing the formula finds at t or u of exactly
// 0 or 1 (a rounding's width outside the segment) is never left out.
struct Box {
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  void add(const Vec3& p) {
    lo_x = std::min(lo_x, p.x());
    lo_y = std::min(lo_y, p.y());
    hi_x = std::max(hi_x, p.x());
    hi_y = std::max(hi_y, p.y());
  }
  void grow() {
    constexpr double kMargin_m = 1e-6;
    lo_x -= kMargin_m, lo_y -= kMargin_m, hi_x += kMargin_m, hi_y += kMargin_m;
  }
  bool meets(const Box& o) const { return lo_x <= o.hi_x && o.lo_x <= hi_x && lo_y <= o.hi_y && o.lo_y <= hi_y; }
};

// Boxes of consecutive runs of `run` segments of a polyline (the last run may be shorter).
void run_boxes(const std::vector<Vec3>& x, int run, std::vector<Box>& out) {
  const int segments = static_cast<int>(x.size()) - 1;
  out.clear();
  for (int s0 = 0; s0 < segments; s0 += run) {
    Box b;
    for (int i = s0; i <= std::min(s0 + run, segments); ++i) b.add(x[i]);
    b.grow();
    out.push_back(b);
  }
}

}  // namespace

LineCrossing closest_crossing(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  LineCrossing best;
  const int na = static_cast<int>(a.size()) - 1, nb = static_cast<int>(b.size()) - 1;
  if (na < 1 || nb < 1) return best;
  // Runs of b's segments boxed together; a's in runs too, so that a run of a meets b's runs once.
  constexpr int kRunB = 4, kRunA = 8;
  // Its own buffers: the bots ask once a tick, outside the step, from whatever thread runs them.
  std::vector<Box> b_runs, a_runs;
  std::vector<int> near_runs;
  run_boxes(b, kRunB, b_runs);
  run_boxes(a, kRunA, a_runs);
  for (int ra = 0; ra < static_cast<int>(a_runs.size()); ++ra) {
    near_runs.clear();
    for (int rb = 0; rb < static_cast<int>(b_runs.size()); ++rb) {
      if (a_runs[ra].meets(b_runs[rb])) near_runs.push_back(rb);
    }
    if (near_runs.empty()) continue;
    for (int i = ra * kRunA; i < std::min(na, (ra + 1) * kRunA); ++i) {
      Box seg;
      seg.add(a[i]);
      seg.add(a[i + 1]);
      seg.grow();
      // b's segments in order, so that of equally close crossings the first is kept.
      for (int rb : near_runs) {
        if (!seg.meets(b_runs[rb])) continue;
        for (int c = rb * kRunB; c < std::min(nb, (rb + 1) * kRunB); ++c)
          consider(a[i], a[i + 1], b[c], b[c + 1], best);
      }
    }
  }
  return best;
}

LineCrossing closest_crossing_all_pairs(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  LineCrossing best;
  for (std::size_t i = 0; i + 1 < a.size(); ++i) {
    for (std::size_t c = 0; c + 1 < b.size(); ++c) consider(a[i], a[i + 1], b[c], b[c + 1], best);
  }
  return best;
}

}  // namespace kenka::detail
