// A worn line breaks where its remaining cross-section can no longer carry its tension: the
// line's strength scales with the cross-section left, A0 - V/bin (the worn volume of a stretch
// over its length), held for three ticks. The break splits the cut segment at the worn spot: the kite keeps the line
// above it, now with a free end, and flies free; the hand keeps the rest (`remnant`), slack.
#include <algorithm>
#include <cmath>

#include "fight/fight_stages.hpp"
#include "flier/flier_scratch.hpp"

namespace kenka::detail {

namespace {

constexpr int kOverloadTicks = 3;  // 25 ms at 120 Hz

// Splits `c` at parameter tau of segment i: nodes [0, i] + cut point, and cut point + [i+1, n].
void split_chain(const ChainState& c, int i, double tau, ChainState& lower, ChainState& upper) {
  const Vec3 x = c.x[i] + tau * (c.x[i + 1] - c.x[i]);
  const Vec3 v = c.v[i] + tau * (c.v[i + 1] - c.v[i]);
  const double m = c.material_m[i] + tau * (c.material_m[i + 1] - c.material_m[i]);
  lower = {};
  upper = {};
  for (int j = 0; j <= i; ++j) {
    lower.x.push_back(c.x[j]);
    lower.v.push_back(c.v[j]);
    lower.material_m.push_back(c.material_m[j]);
  }
  lower.x.push_back(x);
  lower.v.push_back(v);
  lower.material_m.push_back(m);
  for (int j = 0; j < i; ++j) lower.rest_m.push_back(c.rest_m[j]);
  lower.rest_m.push_back(tau * c.rest_m[i]);
  upper.x.push_back(x);
  upper.v.push_back(v);
  upper.material_m.push_back(m);
  upper.rest_m.push_back((1.0 - tau) * c.rest_m[i]);
  for (std::size_t j = i + 1; j < c.x.size(); ++j) {
    upper.x.push_back(c.x[j]);
    upper.v.push_back(c.v[j]);
    upper.material_m.push_back(c.material_m[j]);
    if (j < c.rest_m.size()) upper.rest_m.push_back(c.rest_m[j]);
  }
  // A cut next to a node would leave a stub segment at the new free end, light and short, that
  // the projection can hardly hold (a 1 mm stub stayed at 20-40 % strain, every tick refined to
  // 64 substeps): under half a segment, it joins its neighbour, dropping the node between.
  const double stub_m = 0.5 * c.rest_m[i];
  if (lower.rest_m.size() >= 2 && lower.rest_m.back() < stub_m) {
    const std::size_t k = lower.x.size() - 2;  // the node i, before the cut point
    lower.x.erase(lower.x.begin() + k);
    lower.v.erase(lower.v.begin() + k);
    lower.material_m.erase(lower.material_m.begin() + k);
    lower.rest_m[k - 1] += lower.rest_m[k];
    lower.rest_m.pop_back();
  }
  if (upper.rest_m.size() >= 2 && upper.rest_m.front() < stub_m) {
    upper.x.erase(upper.x.begin() + 1);  // the node i + 1, after the cut point
    upper.v.erase(upper.v.begin() + 1);
    upper.material_m.erase(upper.material_m.begin() + 1);
    upper.rest_m[1] += upper.rest_m[0];
    upper.rest_m.erase(upper.rest_m.begin());
  }
  // A piece of one segment shorter than a millimetre would be a degenerate spring: keep it a
  // millimetre.
  for (double& r : lower.rest_m) r = std::max(r, 1e-3);
  for (double& r : upper.rest_m) r = std::max(r, 1e-3);
  lower.tension_n.assign(lower.rest_m.size(), 0.0);
  upper.tension_n.assign(upper.rest_m.size(), 0.0);
}

}  // namespace

void cut_lines(const Model& model, State& state, std::vector<MatchEvent>& events) {
  const double bin = model.contacts.wear_bin_m;
  for (std::size_t f = 0; f < state.fliers.size(); ++f) {
    FlierState& s = state.fliers[f];
    if (s.line_cut) continue;
    const FlierModel& fm = model.fliers[f];
    const double d = fm.line.width_m;
    const double area = kPi * d * d / 4.0;
    const ChainState& c = s.line;
    // Where it breaks: the first stretch (from the kite) whose tension exceeds what is left of
    // its strength; or, worn or not, a segment pulled beyond the line's breaking load.
    int seg = -1;
    double at_m = 0.0;
    int cutter = -1;
    // Only a spot worn past what the most loaded stretch could take can break: the rest are
    // skipped without looking up their segment, and stretches of the record without such a spot
    // without reading it (wear_record.hpp).
    double most_n = 0.0;
    for (double t : c.tension_n) most_n = std::max(most_n, t);
    const double could_break = 1.0 - most_n / fm.line.breaking_load_n;
    // The same test on the volume, without two divisions a spot: a line's record holds up to a
    // spot a millimetre.
    const double could_break_m3 = could_break * bin * area;
    s.wear.find_worn(could_break_m3, [&](const WearSpot& w) {
      const double worn = w.worn_m3 / bin / area;
      const double left = std::max(0.0, 1.0 - worn);
      const double strength_n = fm.line.breaking_load_n * left;
      const double m = (static_cast<double>(w.bin) + 0.5) * bin;
      const int i = segment_at(c, m);
      if (i == c.segments()) return false;  // worn line now on the reel or gone
      const double tension = c.tension_n.empty() ? 0.0 : c.tension_n[i];
      if (left > 0.0 && tension <= strength_n) return false;
      seg = i;
      at_m = m;
      cutter = w.last_cutter;
      return true;
    });
    if (seg < 0) {
      for (int i = 0; i < c.segments() && i < static_cast<int>(c.tension_n.size()); ++i) {
        if (c.tension_n[i] > fm.line.breaking_load_n) {
          seg = i;
          at_m = 0.5 * (c.material_m[i] + c.material_m[i + 1]);
          break;
        }
      }
    }
    // A line breaks under a load held for a moment, not under the one-substep impulse of a
    // node merged at the reel or a contact snapping shut.
    if (seg < 0) {
      s.overload_ticks = 0;
      continue;
    }
    if (++s.overload_ticks < kOverloadTicks) continue;
    {
      const double span = c.material_m[seg] - c.material_m[seg + 1];
      const double tau = span > 0.0 ? std::clamp((c.material_m[seg] - at_m) / span, 0.0, 1.0) : 0.5;
      ChainState lower, upper;
      split_chain(c, seg, tau, lower, upper);
      const double height = upper.x.front().z();
      s.line = std::move(upper);
      s.remnant = std::move(lower);
      s.line_cut = true;
      events.push_back({state.tick, EventKind::Cut, static_cast<int>(f), cutter, height});
    }
  }
}

}  // namespace kenka::detail
