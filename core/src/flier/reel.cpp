#include <algorithm>

#include "flier/flier_stages.hpp"

namespace kenka::detail {

void reel_line(const FlierModel& flier, FlierState& s, double rate_m_s, double h) {
  if (rate_m_s == 0.0 || s.line_cut) return;  // a cut line's reel holds only the rest
  ChainState& c = s.line;
  const double length = c.length_m();
  double dl = rate_m_s * h;
  dl = std::clamp(dl, flier.min_line_m - length, flier.max_line_m - length);
  if (dl == 0.0) return;
  // Line comes off the reel at the hand: only the hand segment changes, and each node keeps
  // its material coordinate, so what is already flying stays the same line.
  c.rest_m[0] += dl;
  s.reel_material_m += dl;
  const double seg = flier.segment_m;
  if (c.rest_m[0] > 1.5 * seg) {
    const double t = (c.rest_m[0] - seg) / c.rest_m[0];
    const Vec3 x = c.x[0] + t * (c.x[1] - c.x[0]);
    const Vec3 v = c.v[0] + t * (c.v[1] - c.v[0]);
    const double first = c.rest_m[0] - seg;
    c.x.insert(c.x.begin() + 1, x);
    c.v.insert(c.v.begin() + 1, v);
    c.material_m.insert(c.material_m.begin() + 1, c.material_m[1] + seg);
    c.rest_m[0] = seg;
    c.rest_m.insert(c.rest_m.begin(), first);
    c.tension_n.insert(c.tension_n.begin(), c.tension_n[0]);
  } else if (c.rest_m[0] < 0.5 * seg && c.segments() > 1) {
    c.rest_m[1] += c.rest_m[0];
    c.rest_m.erase(c.rest_m.begin());
    c.tension_n.erase(c.tension_n.begin());
    c.x.erase(c.x.begin() + 1);
    c.v.erase(c.v.begin() + 1);
    c.material_m.erase(c.material_m.begin() + 1);
  }
  c.material_m[0] = s.reel_material_m;
}

}  // namespace kenka::detail
