#include "contact/line_on_line.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "contact/contact_geometry.hpp"
#include "contact/hooks.hpp"
#include "kenka/segment_distance.hpp"
#include "platform/wide_kernels.hpp"

namespace kenka::detail {

namespace {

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

}  // namespace

KENKA_CHAIN_CLONES void lines_touch(const Model& model, State& state, std::vector<FlierScratch>& scratch, double h,
                                    bool first_pass, const Broadphase& bp, ContactStats& stats, HookPass& pass) {
  const ContactModel& cm = model.contacts;
  stats.touches.clear();
  std::vector<Hook>& hooks = state.contacts.hooks;
  // Where each crossing was at the start of the substep: the wear of this substep is laid
  // from there to where it is now (several segment pairs may hold one crossing).
  pass.before = hooks;
  pass.matched.assign(hooks.size(), 0);
  pass.fresh.clear();
  const std::vector<Hook>& before = pass.before;
  std::vector<std::uint8_t>& matched = pass.matched;
  std::vector<Hook>& fresh = pass.fresh;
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
      const Hook at{A.flier, A.chain, B.flier, B.chain, s_a, s_b};  // this crossing, as a hook would name it
      // The crossing's hook: the nearest tracked one of these two chains.
      for (std::size_t k = 0; k < hooks.size(); ++k) {
        Hook& hk = hooks[k];
        if (same_crossing(hk, at)) {
          hook = &hk;
          then = &before[k];
          matched[k] = 1;
          break;
        }
      }
      const double s = ((b0 + u * (b1 - b0)) - (a0 + t * (a1 - a0))).dot(n);
      if (!hook) {
        for (Hook& hk : fresh) {
          if (same_crossing(hk, at)) hook = &hk;
        }
      }
      if (!hook) {
        // A contact event when two lines meet that were not touching anywhere.
        const auto same_pair = [&](const Hook& hk) { return same_chains(hk, at); };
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
}

}  // namespace kenka::detail
