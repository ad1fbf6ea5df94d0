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
// shorter; a multiplier that would push is dropped), and a chain end fixed on the kite moves
// the kite as a rigid body through its effective mass at that point. The line and the tails
// share the kite, so they are projected in turn (block Gauss-Seidel) inside each iteration.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "stages.hpp"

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

// Nearly taut segments join the system too: a straight line at its rest length is taut, and
// leaving such segments out would let each iteration straighten only a few of them. A joined
// segment that would have to push is dropped.
constexpr double kSlackStrain = 1e-3;

struct ProjectionWork {
  std::vector<Vec3> grad;  // unit e_i: gradient of C_i with respect to x_{i+1}
  std::vector<double> c;   // constraint values
  std::vector<double> diag, off, rhs, mu;
  std::vector<char> active;
  std::vector<double> diag_base, couple;  // the system before rows are dropped
  std::vector<Vec3> x_saved;
};

// W_j v for node j of a chain (0 for the hand and the nodes on the kite).
[[gnu::always_inline]] inline Vec3 node_w(const ChainScratch& cs, int j, const Vec3& v) {
  const double wn = cs.w_normal[j];
  if (wn == 0.0) return Vec3::Zero();
  const Vec3& t = cs.tangent[j];
  return wn * v + (cs.w_tangent[j] - wn) * t.dot(v) * t;
}

// One Newton step of the chain's constraints. Returns the largest strain before the step.
double project_chain_once(const KiteModel& km, const ChainEnds& ends, ChainState& chain, ChainScratch& cs,
                          KiteBodyState& kite, KiteScratch& ks, double tolerance, ProjectionWork& wk) {
  const int n = chain.segments();
  attach_to_kite(ends, kite, chain);
  wk.grad.resize(n);
  wk.c.resize(n);
  wk.diag.resize(n);
  wk.off.resize(n);
  wk.rhs.resize(n);
  wk.mu.resize(n);
  wk.active.resize(n);
  double worst = 0.0;
  bool any = false;
  for (int i = 0; i < n; ++i) {
    const Vec3 e = chain.x[i + 1] - chain.x[i];
    const double l = chain.rest_m[i];
    const double len = e.norm();
    wk.c[i] = len - l;
    wk.grad[i] = len > 0.0 ? Vec3(e / len) : Vec3::Zero();
    const double strain = len / l - 1.0;
    wk.active[i] = strain > -kSlackStrain;
    any = any || wk.active[i];
    worst = std::max(worst, strain);
  }
  if (!any || worst <= tolerance) return worst;

  // Effective inverse mass of the kite point along a gradient.
  const Vec3 lever = kite.q * ends.kite_point_body;
  auto kite_term = [&](const Vec3& g) {
    const Vec3 rg = lever.cross(g);
    return g.squaredNorm() * ks.inv_mass + rg.dot(ks.inv_inertia_world * rg);
  };

  // W_j = w_n I + (w_t - w_n) t t^T, so g.W_j g' = w_n g.g' + (w_t - w_n)(t.g)(t.g'): with the
  // tangent's dot products against the two neighbouring gradients the system needs no
  // matrix-vector products. diag_base and couple do not change between passes.
  wk.diag_base.resize(n);
  wk.couple.resize(n);
  for (int i = 0; i < n; ++i) {
    const Vec3& g = wk.grad[i];
    double d = 0.0;
    for (int j : {i, i + 1}) {
      const double wn = cs.w_normal[j];
      if (wn == 0.0) continue;
      const double tg = cs.tangent[j].dot(g);
      d += wn + (cs.w_tangent[j] - wn) * tg * tg;
    }
    if (i == 0 && ends.first_on_kite) d += kite_term(g);
    if (i == n - 1 && ends.last_on_kite) d += kite_term(g);
    wk.diag_base[i] = d;
    wk.couple[i] = 0.0;
    if (i + 1 < n) {
      const double wn = cs.w_normal[i + 1];
      if (wn != 0.0) {
        const Vec3& t = cs.tangent[i + 1];
        wk.couple[i] = -(wn * g.dot(wk.grad[i + 1]) + (cs.w_tangent[i + 1] - wn) * t.dot(g) * t.dot(wk.grad[i + 1]));
      }
    }
  }
  for (int pass = 0; pass < 4; ++pass) {
    for (int i = 0; i < n; ++i) {
      if (!wk.active[i]) {
        wk.diag[i] = 1.0;
        wk.off[i] = 0.0;
        wk.rhs[i] = 0.0;
        continue;
      }
      wk.diag[i] = wk.diag_base[i];
      wk.rhs[i] = wk.c[i];
      wk.off[i] = (i + 1 < n && wk.active[i + 1]) ? wk.couple[i] : 0.0;
    }
    // Thomas algorithm on the symmetric tridiagonal system (diag, off) mu = rhs.
    for (int i = 1; i < n; ++i) {
      const double m = wk.off[i - 1] / wk.diag[i - 1];
      wk.diag[i] -= m * wk.off[i - 1];
      wk.rhs[i] -= m * wk.rhs[i - 1];
    }
    wk.mu[n - 1] = wk.rhs[n - 1] / wk.diag[n - 1];
    for (int i = n - 2; i >= 0; --i) wk.mu[i] = (wk.rhs[i] - wk.off[i] * wk.mu[i + 1]) / wk.diag[i];
    bool pushed = false;
    for (int i = 0; i < n; ++i) {
      if (wk.active[i] && wk.mu[i] < 0.0) {
        wk.active[i] = 0;
        pushed = true;
      }
    }
    if (!pushed) break;
    if (pass == 3) {
      for (int i = 0; i < n; ++i) wk.mu[i] = std::max(0.0, wk.mu[i]);
    }
  }

  // Delta x_j = -W_j (grad_j C_j mu_j + grad_j C_{j-1} mu_{j-1}) = W_j (g_j mu_j - g_{j-1} mu_{j-1}).
  // Far from the solution (a line snapping taut, the kite turning on its bridle) a full
  // Newton step can overshoot; the step is halved until the worst stretch decreases
  // (backtracking line search on max C_i / l_i).
  constexpr double kSearchAbove = 1e-2;  // below this the full step is taken
  const bool search = worst >= kSearchAbove;
  if (search) wk.x_saved = chain.x;
  const KiteBodyState kite_saved = kite;
  const Vec3 dx_saved = ks.dx_correction, dtheta_saved = ks.dtheta_correction;
  double step = 1.0;
  for (int trial = 0; trial < 4; ++trial, step *= 0.5) {
    for (int j = 0; j <= n; ++j) {
      if (cs.w_normal[j] == 0.0) continue;
      Vec3 d = Vec3::Zero();
      if (j < n) d += wk.grad[j] * wk.mu[j];
      if (j > 0) d -= wk.grad[j - 1] * wk.mu[j - 1];
      chain.x[j] = (search ? wk.x_saved[j] : chain.x[j]) + node_w(cs, j, step * d);
    }
    if (ends.first_on_kite && wk.mu[0] != 0.0 && ks.inv_mass > 0.0) {
      apply_kite_correction(km, kite, ks, lever, step * wk.grad[0] * wk.mu[0]);
    }
    if (ends.last_on_kite && wk.mu[n - 1] != 0.0 && ks.inv_mass > 0.0) {
      apply_kite_correction(km, kite, ks, lever, -step * wk.grad[n - 1] * wk.mu[n - 1]);
    }
    attach_to_kite(ends, kite, chain);
    if (!search || trial == 3 || max_strain(chain) < worst) break;
    kite = kite_saved;
    ks.dx_correction = dx_saved;
    ks.dtheta_correction = dtheta_saved;
  }
  for (int i = 0; i < n; ++i) cs.impulse_sum[i] += step * wk.mu[i];
  attach_to_kite(ends, kite, chain);
  return worst;
}

}  // namespace

double fast_projection(const Model& model, const FlierModel& flier, FlierState& s, FlierScratch& scratch, double) {
  thread_local ProjectionWork wk;
  const auto& settings = model.projection;
  const ChainEnds line = line_ends(flier, s);
  for (int it = 0; it < settings.max_iterations; ++it) {
    const double tol = settings.strain_tolerance;
    double worst = project_chain_once(flier.kite, line, s.line, scratch.chains[0], s.kite, scratch.kite, tol, wk);
    for (std::size_t t = 0; t < s.tails.size(); ++t) {
      worst = std::max(worst, project_chain_once(flier.kite, tail_ends(flier, t), s.tails[t], scratch.chains[1 + t],
                                                 s.kite, scratch.kite, tol, wk));
    }
    if (s.line_cut && s.remnant.segments() > 0) {
      worst = std::max(worst, project_chain_once(flier.kite, remnant_ends(), s.remnant, scratch.chains[remnant_slot(s)],
                                                 s.kite, scratch.kite, tol, wk));
    }

    if (worst <= settings.strain_tolerance) break;
  }
  double left = max_strain(s.line);
  for (const auto& t : s.tails) left = std::max(left, max_strain(t));
  if (s.line_cut) left = std::max(left, max_strain(s.remnant));
  return left;
}

}  // namespace kenka::detail
