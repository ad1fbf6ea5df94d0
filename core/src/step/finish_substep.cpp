// End of a substep: velocities from the corrected positions (Goldenthal et al.: v = dx / h),
// the kite's velocity from its position and rotation corrections, and segment tensions.
#include <cmath>

#include "platform/wide_kernels.hpp"
#include "step/stages.hpp"

namespace kenka::detail {

namespace {

KENKA_CHAIN_CLONES void chain_finish(ChainState& c, const ChainScratch& cs, double h) {
  const double inv_h = 1.0 / h;
  for (std::size_t j = 0; j < c.x.size(); ++j) {
    if (cs.inv_mass[j] != 0.0) c.v[j] = (c.x[j] - cs.x_prev[j]) * inv_h;
  }
  // Constraint force of segment i: |grad C_i| sum(mu_i) / h^2, with |grad C_i| = 1 for
  // C_i = |e_i| - l_i.
  c.tension_n.resize(c.rest_m.size());
  for (std::size_t i = 0; i < c.rest_m.size(); ++i) {
    c.tension_n[i] = cs.spring_n[i] + cs.impulse_sum[i] * (inv_h * inv_h);
  }
}

}  // namespace

void finish_substep(const FlierModel& flier, FlierState& s, FlierScratch& scratch, double h) {
  KiteBodyState& k = s.kite;
  const KiteScratch& ks = scratch.kite;
  k.v += ks.dx_correction / h;
  k.w_body += k.q.toRotationMatrix().transpose() * ks.dtheta_correction / h;
  attach_to_kite(line_ends(flier, s), k, scratch.kite, s.line);
  for (std::size_t t = 0; t < s.tails.size(); ++t) attach_to_kite(tail_ends(flier, t), k, scratch.kite, s.tails[t]);
  chain_finish(s.line, scratch.chains[0], h);
  for (std::size_t t = 0; t < s.tails.size(); ++t) chain_finish(s.tails[t], scratch.chains[1 + t], h);
  if (s.line_cut && s.remnant.segments() > 0) chain_finish(s.remnant, scratch.chains[remnant_slot(s)], h);
  k.spar_load_n = s.line.tension_n.empty() ? 0.0 : std::max(0.0, s.line.tension_n.back());
}

}  // namespace kenka::detail
