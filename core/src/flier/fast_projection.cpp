// Inextensibility by fast projection (Goldenthal, Harmon, Fattal, Bercovier, Grinspun,
// "Efficient Simulation of Inextensible Cloth", SIGGRAPH 2007, Algorithm 1): after the
// unconstrained step, repeat x <- x - W grad C^T mu with (grad C W grad C^T) mu = C until
// every segment is within tolerance. For a chain the system is tridiagonal and solved exactly
// in O(n). Here C_i = |x_{i+1} - x_i| - l_i (the paper uses |e|^2 / l - l; the distance form
// has the same solution and converges in fewer iterations from large stretches).
// W is the inverse of the matrix the unconstrained step was implicit in: M + h D for a node
// with implicit drag D, I + h D for the kite's rotation with implicit damping. With plain M^-1
// the steady state would depend on the time step, since the implicit drag and damping also
// resist the projection's correction.
// Two deviations, both needed for kites: constraints are one-sided (a slack line may be
// shorter: a segment's multipliers summed over the substep, with what the tension predictor
// pulled, may not push; a row that would is held at that bound), and a chain end fixed on the kite moves
// the kite as a rigid body through its effective mass at that point. The line and the tails
// share the kite, so they are projected in turn (block Gauss-Seidel) inside each iteration.
#include <algorithm>
#include <cmath>
#include <limits>

#include "flier/flier_stages.hpp"
#include "flier/tridiagonal.hpp"
#include "platform/wide_kernels.hpp"

namespace kenka::detail {

void apply_kite_correction(const KiteModel& km, KiteBodyState& kite, KiteScratch& ks, const Vec3& lever_world,
                           const Vec3& impulse_like) {
  (void)km;
  const Vec3 dx = impulse_like * ks.inv_mass;
  const Vec3 dtheta = ks.inv_inertia_world * lever_world.cross(impulse_like);
  kite.x += dx;
  const Quat dq(0.0, 0.5 * dtheta.x(), 0.5 * dtheta.y(), 0.5 * dtheta.z());
  Quat q = kite.q;
  q.coeffs() += (dq * kite.q).coeffs();
  kite.q = q.normalized();
  ks.dx_correction += dx;
  ks.dtheta_correction += dtheta;
}

namespace {

using ProjectionWork = FlierWork::Projection;

// The chain's constraints C_i = |x_(i+1) - x_i| - l_i: their values in wk.c, unit gradients in
// wk.grad, and which rows join the system (wk.active); returns the largest strain. `any`: some
// row joined; `all`: every row did.
KENKA_PART_OF_CLONES double measure_constraints(const ChainState& chain, ChainScratch& cs, ProjectionWork& wk,
                                                bool& any, bool& all) {
  const int n = chain.segments();
  wk.grad.resize(n);
  wk.c.resize(n);
  wk.diag.resize(n);
  wk.off.resize(n);
  wk.rhs.resize(n);
  wk.mu.resize(n);
  wk.active.resize(n);
  // Raw pointers: through the vectors the compiler reloads each one's data after every store.
  const Vec3* x = chain.x.data();
  const double* rest = chain.rest_m.data();
  double* c = wk.c.data();
  Vec3* grad = wk.grad.data();
  char* active = wk.active.data();
  double worst = 0.0;
  any = false;
  all = true;
  // In passes (see chain_drag.cpp): the segments, their lengths and inverses packed, the rest.
  wk.len.resize(n);
  wk.inv_len.resize(n);
  double* seg_len = wk.len.data();
  double* inv_len = wk.inv_len.data();
  for (int i = 0; i < n; ++i) {
    grad[i] = x[i + 1] - x[i];
    seg_len[i] = grad[i].squaredNorm();
  }
  for (int i = 0; i < n; ++i) {
    seg_len[i] = std::sqrt(seg_len[i]);
    inv_len[i] = 1.0 / (seg_len[i] + 1e-300);  // + 1e-300: 0 is not divided by; a real length is as it was
  }
  // What the tension predictor pulled, with the lengths just measured (tension_predictor.cpp).
  if (cs.pulled_pending > 0) {
    const double* k = cs.predicted_k.data();
    double* pulled = cs.impulse_sum.data();
    for (int i = 0; i < cs.pulled_pending; ++i) pulled[i] = k[i] * seg_len[i];
    cs.pulled_pending = 0;
  }
  for (int i = 0; i < n; ++i) {
    const double l = rest[i];
    const double len = seg_len[i];
    c[i] = len - l;
    grad[i] = len > 0.0 ? Vec3(grad[i] * inv_len[i]) : Vec3::Zero();
    // Nearly taut segments (kSlackStrain) join the system, and a slack segment that has pulled
    // this substep too: it may give that back. A joined row that would push is dropped below.
    active[i] = len > l * (1.0 - kSlackStrain) || cs.impulse_sum[i] > 0.0;
    any = any || active[i];
    all = all && active[i];
    // The strain's division only where it may be the largest so far.
    if (c[i] > worst * l) worst = std::max(worst, len / l - 1.0);
  }
  return worst;
}

// The system's rows as the step sets them up, before any is dropped: wk.diag_base and wk.couple.
KENKA_PART_OF_CLONES void set_up_system(const ChainEnds& ends, const ChainScratch& cs, const KiteBodyState& kite,
                                        const KiteScratch& ks, ProjectionWork& wk, int n) {
  const Vec3* grad = wk.grad.data();
  // Effective inverse mass of the kite point along a gradient.
  const Vec3 lever = kite.q * ends.kite_point_body;
  auto kite_term = [&](const Vec3& g) {
    const Vec3 rg = lever.cross(g);
    return g.squaredNorm() * ks.inv_mass + rg.dot(ks.inv_inertia_world * rg);
  };

  // W_j = w_n I + (w_t - w_n) t t^T, so g.W_j g' = w_n g.g' + (w_t - w_n)(t.g)(t.g'): with the
  // tangent's dot products against the two neighbouring gradients the system needs no
  // matrix-vector products. diag_base and couple do not change between passes. A node with
  // w_n = 0 (the hand, a node on the kite) has w_t = 0 too and adds nothing.
  wk.diag_base.resize(n);
  wk.couple.resize(n);
  const double* wn = cs.w_normal.data();
  const double* wt = cs.w_tangent.data();
  const Vec3* tangent = cs.tangent.data();
  double* diag_base = wk.diag_base.data();
  double* couple = wk.couple.data();
  // g_i.W_i g_i, node i's share of row i, computed with row i - 1's coupling.
  double before = 0.0;
  {
    const double tg = tangent[0].dot(grad[0]);
    before = wn[0] + (wt[0] - wn[0]) * tg * tg;
  }
  for (int i = 0; i < n; ++i) {
    const Vec3& g = grad[i];
    const int j = i + 1;
    const double tg = tangent[j].dot(g);
    double d = before + wn[j] + (wt[j] - wn[j]) * tg * tg;
    if (i == 0 && ends.first_on_kite) d += kite_term(g);
    if (i == n - 1 && ends.last_on_kite) d += kite_term(g);
    diag_base[i] = d;
    if (i + 1 < n) {
      const Vec3& g_next = grad[i + 1];
      const double tg_next = tangent[j].dot(g_next);
      couple[i] = -(wn[j] * g.dot(g_next) + (wt[j] - wn[j]) * tg * tg_next);
      before = wn[j] + (wt[j] - wn[j]) * tg_next * tg_next;
    } else {
      couple[i] = 0.0;
    }
  }
}

// The multipliers wk.mu: the tridiagonal system solved, and solved again without the rows that
// would push (a rope's segments only pull), up to four passes.
KENKA_PART_OF_CLONES void solve_multipliers(const ChainScratch& cs, ProjectionWork& wk, int n, bool all) {
  const double* diag_base = wk.diag_base.data();
  const double* couple = wk.couple.data();
  const double* c = wk.c.data();
  char* active = wk.active.data();
  double* diag = wk.diag.data();
  double* off = wk.off.data();
  double* rhs = wk.rhs.data();
  double* mu = wk.mu.data();
  const double* pulled = cs.impulse_sum.data();
  for (int pass = 0; pass < 4; ++pass) {
    // Every row joined (a line in flight): the system as set up.
    if (all) {
      std::copy(diag_base, diag_base + n, diag);
      std::copy(couple, couple + n, off);
      std::copy(c, c + n, rhs);
    }
    // A row left out holds its multiplier at its bound: minus what the segment has pulled so
    // far this substep (the total may not push), 0 for a slack segment.
    for (int i = 0; i < n && !all; ++i) {
      if (!active[i]) {
        diag[i] = 1.0;
        off[i] = 0.0;
        rhs[i] = -cs.impulse_sum[i];
        continue;
      }
      diag[i] = diag_base[i];
      rhs[i] = c[i];
      off[i] = (i + 1 < n && active[i + 1]) ? couple[i] : 0.0;
      if (i > 0 && !active[i - 1]) rhs[i] -= couple[i - 1] * -cs.impulse_sum[i - 1];
      if (i + 1 < n && !active[i + 1]) rhs[i] -= couple[i] * -cs.impulse_sum[i + 1];
    }
    solve_tridiagonal_twisted(n, wk.diag, wk.off, wk.rhs, wk.mu);
    // Whether a row would push, in a pass without a branch; then which.
    int pushed = 0;
    for (int i = 0; i < n; ++i) pushed |= active[i] & (mu[i] < -pulled[i] ? 1 : 0);
    if (!pushed) break;
    for (int i = 0; i < n; ++i) {
      if (active[i] && mu[i] < -pulled[i]) active[i] = 0;
    }
    all = false;
    if (pass == 3) {
      for (int i = 0; i < n; ++i) mu[i] = std::max(-cs.impulse_sum[i], mu[i]);
    }
  }
}

// The step Delta x = W J^T mu taken, halved while it does not lessen a large stretch; returns the
// step's length (1, or the fraction taken).
KENKA_PART_OF_CLONES double take_step(const KiteModel& km, const ChainEnds& ends, ChainState& chain,
                                      const ChainScratch& cs, KiteBodyState& kite, KiteScratch& ks, ProjectionWork& wk,
                                      double worst) {
  const int n = chain.segments();
  const double* wn = cs.w_normal.data();
  const double* wt = cs.w_tangent.data();
  const Vec3* tangent = cs.tangent.data();
  const Vec3* grad = wk.grad.data();
  const double* mu = wk.mu.data();
  const Vec3 lever = kite.q * ends.kite_point_body;
  // Delta x_j = -W_j (grad_j C_j mu_j + grad_j C_{j-1} mu_{j-1}) = W_j (g_j mu_j - g_{j-1} mu_{j-1}).
  // Far from the solution (a line snapping taut, the kite turning on its bridle) a full
  // Newton step can overshoot; the step is halved until the worst stretch decreases
  // (backtracking line search on max C_i / l_i).
  constexpr double kSearchAbove = 1e-2;  // below this the full step is taken
  const bool search = worst >= kSearchAbove;
  if (search) wk.x_saved = chain.x;
  const KiteBodyState kite_saved = kite;
  const Vec3 dx_saved = ks.dx_correction, dtheta_saved = ks.dtheta_correction;
  Vec3* xm = chain.x.data();
  const Vec3* x_from = search ? wk.x_saved.data() : xm;
  double step = 1.0;
  for (int trial = 0; trial < 4; ++trial, step *= 0.5) {
    for (int j = 0; j <= n; ++j) {
      if (wn[j] == 0.0) continue;
      Vec3 d = Vec3::Zero();
      if (j < n) d += grad[j] * mu[j];
      if (j > 0) d -= grad[j - 1] * mu[j - 1];
      d *= step;
      const Vec3& t = tangent[j];
      xm[j] = x_from[j] + (wn[j] * d + (wt[j] - wn[j]) * t.dot(d) * t);
    }
    if (ends.first_on_kite && wk.mu[0] != 0.0 && ks.inv_mass > 0.0) {
      apply_kite_correction(km, kite, ks, lever, step * wk.grad[0] * wk.mu[0]);
    }
    if (ends.last_on_kite && wk.mu[n - 1] != 0.0 && ks.inv_mass > 0.0) {
      apply_kite_correction(km, kite, ks, lever, -step * wk.grad[n - 1] * wk.mu[n - 1]);
    }
    attach_to_kite(ends, kite, ks, chain);
    if (!search || trial == 3 || max_strain(chain) < worst) break;
    kite = kite_saved;
    ks.dx_correction = dx_saved;
    ks.dtheta_correction = dtheta_saved;
  }
  return step;
}

// One Newton step of the chain's constraints. Returns the largest strain before the step.
// `expect_within`: the chain is likely within the tolerance already (a step just took it there
// from near), so its strain is checked first by max_strain, which takes no square root or
// division where a segment is within the strain found so far; the same value as the step's own
// evaluation, which follows only when a step is due.
KENKA_CHAIN_CLONES double project_chain_once(const KiteModel& km, const ChainEnds& ends, ChainState& chain,
                                             ChainScratch& cs, KiteBodyState& kite, KiteScratch& ks, double tolerance,
                                             ProjectionWork& wk, bool expect_within) {
  const int n = chain.segments();
  cs.stepped = false;
  attach_to_kite(ends, kite, ks, chain);
  if (expect_within && !cs.must_project) {
    const double strain = max_strain(chain);
    if (strain <= tolerance) return strain;
  }
  bool any = false, all = true;
  const double worst = measure_constraints(chain, cs, wk, any, all);
  if (!any || (worst <= tolerance && !cs.must_project)) return worst;
  cs.must_project = false;
  set_up_system(ends, cs, kite, ks, wk, n);
  solve_multipliers(cs, wk, n, all);
  const double step = take_step(km, ends, chain, cs, kite, ks, wk, worst);
  const double* mu = wk.mu.data();
  for (int i = 0; i < n; ++i) cs.impulse_sum[i] += step * mu[i];
  cs.stepped = true;
  return worst;
}

// A Newton step from a strain below this leaves a chain well within the tolerance (the
// convergence is quadratic: a tail at 2e-6 before its step is at 1e-12 after it).
constexpr double kExpectWithin = 1e-4;

// The tails brought to their lengths in turn, each by up to kTailSteps Newton steps, in up to
// kTailSweeps sweeps: a free tail needs two steps, and a sweep more finds it still. The bounds
// are for tails that do not converge soon (crumpled or stretched far by the contacts), which
// would otherwise take up to 12 steps in each of 12 sweeps every round; bounded, an unsettled
// tail takes its further steps in the next rounds, with the line's between. Returns the tails'
// worst strain of the last sweep and whether that sweep moved none of them (`still`): then
// the strains found are the tails' now. `again`: a round after the first, when the tails were
// mostly left within the tolerance and are checked first.
constexpr int kTailSteps = 3, kTailSweeps = 2;

double project_tails(const Model& model, const FlierModel& flier, FlierState& s, FlierScratch& scratch,
                     ProjectionWork& wk, bool again, bool& still) {
  const double tol = model.projection.tail_strain_tolerance;
  double worst = 0.0;
  still = true;
  for (int sweep = 0; sweep < kTailSweeps; ++sweep) {
    still = true;
    worst = 0.0;
    for (std::size_t t = 0; t < s.tails.size(); ++t) {
      double last = 1.0;  // the tail's strain before its last step in this sweep
      for (int it = 0; it < kTailSteps; ++it) {
        const double w = project_chain_once(flier.kite, tail_ends(flier, t), s.tails[t], scratch.chains[1 + t], s.kite,
                                            scratch.kite, tol, wk, again || sweep > 0 || last < kExpectWithin);
        last = w;
        worst = std::max(worst, w);
        if (w <= tol) break;
        still = false;
      }
    }
    if (still) break;
  }
  return worst;
}

}  // namespace

// The tails come first and are taken to their lengths before the line: their unconstrained step
// leaves them stretched far more than the line (measured on the benchmark's 200-segment flight:
// 7-14 % against 0.09 %, the ribbons' drag on nodes of 8 mm), and each of their corrections
// moves the kite. Projected after the line, they moved it enough to stretch the line's last
// segment to 2e-5 again, and the line took 2.27 Newton steps and 1.65 checks a substep; after
// them, the line's one step leaves it at 2e-8, and it takes 1.00 steps and 1.00 checks.
double fast_projection(const Model& model, const FlierModel& flier, FlierState& s, FlierScratch& scratch, double,
                       FlierWork& work) {
  ProjectionWork& wk = work.projection;
  const auto& settings = model.projection;
  const double tol = settings.strain_tolerance;
  const ChainEnds line = line_ends(flier, s);
  double line_before = std::numeric_limits<double>::infinity(), remnant_before = line_before;
  for (int it = 0; it < settings.max_iterations; ++it) {
    ++scratch.projection_iterations;
    bool tails_still = true;
    double worst = project_tails(model, flier, s, scratch, wk, it > 0, tails_still);
    const double line_worst =
        project_chain_once(flier.kite, line, s.line, scratch.chains[0], s.kite, scratch.kite, tol, wk, it > 0);
    worst = std::max(worst, line_worst);
    bool moved = line_worst > tol || !tails_still;
    bool gained = line_worst != line_before;  // the step before changed the worst segment
    line_before = line_worst;
    if (s.line_cut && s.remnant.segments() > 0) {
      const double w = project_chain_once(flier.kite, remnant_ends(), s.remnant, scratch.chains[remnant_slot(s)],
                                          s.kite, scratch.kite, tol, wk, it > 0);
      worst = std::max(worst, w);
      moved = moved || w > tol;
      gained = gained || w != remnant_before;
      remnant_before = w;
    }
    // With the tails settled, an iteration whose lines start their step exactly as stretched as
    // the one before is the last: the worst segment is one that no step moves (the solve holds
    // its row at its bound, or its ends cannot move), and the rest would go on the same. A cut
    // line lying crumpled on the ground in the standard match had stayed at 1.75e-4 through all
    // twelve iterations, twice a substep, from its 90th second on; from the same states,
    // seconds 95-115 of the match took 0.94 of the time with this stop (the fliers 77 -> 64 ms
    // a simulated second, ground and finish 21 -> 11), seconds 1-21 0.97.
    if (moved && tails_still && !gained) break;
    // The tails' last sweep moved none of them, and neither line moved after it: every strain
    // found is the chain's now.
    if (!moved) {
      // A step the predictor called for from within the tolerance (must_project) leaves the
      // line other than measured: then it is measured again.
      scratch.line_strain = scratch.chains[0].stepped ? max_strain(s.line) : line_worst;
      return worst;
    }
  }
  double left = max_strain(s.line);
  scratch.line_strain = left;
  for (const auto& t : s.tails) left = std::max(left, max_strain(t));
  if (s.line_cut) left = std::max(left, max_strain(s.remnant));
  return left;
}

}  // namespace kenka::detail
