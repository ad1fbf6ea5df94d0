// The contacts' extra rounds (step.cpp) start with one Newton step of the touching chains'
// lengths and their line-on-line contacts together. Taken in turn, the projection and the
// contacts undo each other where lines are pressed round each other under tension: the
// projection pulls a bent line straight through the line it bends round, the contact pushes it
// back out, stretching it again, and each round took back a few per cent of the stretch (in the
// standard match's tangle of five lines at 80-90 s, 6.4e-3 before the first round, 6.1e-3
// before the second). Solved together, the lines' pulls meet at the contacts as they do in a
// line over a peg.
//
// The step is the fast projection's (Goldenthal et al. 2007, fast_projection.cpp) with the
// contacts as more rows of the same system: with J the constraints' gradients and W the nodes'
// inverse masses (the implicit drag's, as there), (J W J^T) lambda = C, x <- x - W J^T lambda.
// Each chain's own rows are tridiagonal and solved exactly; the contacts couple them, and are
// taken by the Schur complement S = C_cc - B^T A^-1 B (one tridiagonal solve per contact and
// chain), a small dense system whose multipliers may only push: a linear complementarity
// problem, solved by projected Gauss-Seidel (Erleben, "Numerical methods for linear
// complementarity problems in physics-based animation", SIGGRAPH 2013 course). The segments are
// a rope's: one whose multiplier would push over the substep leaves the system, one outside it
// (slack) that the step would stretch joins, and the step is solved again. A chain's end on the
// kite moves the kite through its effective mass there, as in the projection; the hand is held.
// Friction is not in the step; the contact pass after it applies it as before. What it saves in
// a tangle of lines, in retries and time, is in bench/RESULTS.md (session 18).
#include <algorithm>
#include <array>
#include <cmath>

#include "contact/contact_stages.hpp"
#include "flier/flier_stages.hpp"
#include "flier/tridiagonal.hpp"

namespace kenka::detail {

namespace {

constexpr int kSolves = 3;                  // the step, and again twice at most with its segments changed
constexpr int kSweeps = 30;                 // projected Gauss-Seidel over the contacts
constexpr double kMostMovedPerOff = 100.0;  // see the end of project_touching_chains

// W_j v: the node's inverse mass across and along the chain (integrate.cpp).
Vec3 apply_w(const ChainScratch& cs, int j, const Vec3& v) {
  const Vec3& t = cs.tangent[j];
  return cs.w_normal[j] * v + (cs.w_tangent[j] - cs.w_normal[j]) * t.dot(v) * t;
}

struct Chain {
  int flier = 0, slot = 0;
  ChainState* c = nullptr;
  ChainScratch* cs = nullptr;
  // An end on the kite moves the kite as a rigid body through its effective mass at that
  // point, as in the projection; the nodes there have no inverse mass of their own.
  ChainEnds ends;
  const KiteModel* km = nullptr;
  KiteBodyState* kite = nullptr;
  KiteScratch* ks = nullptr;
  double kite_term(const Vec3& g) const {
    const Vec3 rg = (kite->q * ends.kite_point_body).cross(g);
    return g.squaredNorm() * ks->inv_mass + rg.dot(ks->inv_inertia_world * rg);
  }
  std::vector<Vec3> grad;     // per segment: its unit direction
  std::vector<double> value;  // per segment: length - rest
  std::vector<char> row;      // per segment: in the system
  std::vector<double> diag, off, y, mu;
  std::vector<double> work_diag, work_rhs;
  std::vector<Vec3> dx;  // the step's displacement of each node
  int segments() const { return c->segments(); }
  // out = A^-1 rhs, A the chain's rows (a segment out of the system has the row mu = 0).
  void solve(const std::vector<double>& rhs, std::vector<double>& out) {
    const int n = segments();
    work_diag = diag;
    work_rhs = rhs;
    out.resize(n);
    solve_tridiagonal_twisted(n, work_diag, off, work_rhs, out);
  }
};

// One side of a contact: where on which chain, and its sign (a is pushed along -n, b along +n).
struct Side {
  int chain = 0, seg = 0;
  double t = 0.0, sign = 1.0;
  std::array<double, 3> b{};  // B's entries on rows seg - 1, seg, seg + 1
  std::vector<double> z;      // A^-1 B: the chain's rows' answer to this contact
  // The contact's gradient at node j.
  Vec3 jac(int j, const Vec3& n) const {
    if (j == seg) return sign * (1.0 - t) * n;
    if (j == seg + 1) return sign * t * n;
    return Vec3::Zero();
  }
};

struct Contact {
  std::array<Side, 2> side;
  Vec3 n = Vec3::Zero();
  double value = 0.0;  // n . (p_b - p_a) - r_sum: negative where they overlap
};

// A chain's rows, and y = A^-1 C, for the segments now in the system.
void set_up_rows(Chain& ch) {
  const int n = ch.segments();
  const ChainScratch& cs = *ch.cs;
  ch.diag.resize(n);
  ch.off.resize(n);
  std::vector<double> rhs(n, 0.0);
  for (int i = 0; i < n; ++i) {
    if (!ch.row[i]) {
      ch.diag[i] = 1.0;
      ch.off[i] = 0.0;
      continue;
    }
    const Vec3& g = ch.grad[i];
    ch.diag[i] = g.dot(apply_w(cs, i, g)) + g.dot(apply_w(cs, i + 1, g));
    if ((i == 0 && ch.ends.first_on_kite) || (i == n - 1 && ch.ends.last_on_kite)) ch.diag[i] += ch.kite_term(g);
    if (!(ch.diag[i] > 0.0)) ch.diag[i] = 1.0;  // both ends held: nothing can move it
    ch.off[i] = (i + 1 < n && ch.row[i + 1]) ? -g.dot(apply_w(cs, i + 1, ch.grad[i + 1])) : 0.0;
    rhs[i] = ch.value[i];
  }
  ch.solve(rhs, ch.y);
}

// B's column for one side (the chain's rows' gradients against the contact's, through W), and
// its answer z = A^-1 B.
void couple(Chain& ch, Side& s, const Vec3& n) {
  const int segs = ch.segments();
  std::vector<double> column(segs, 0.0);
  for (int q = 0; q < 3; ++q) {
    const int i = s.seg - 1 + q;
    s.b[q] = 0.0;
    if (i < 0 || i >= segs || !ch.row[i]) continue;
    // dC_i/dx_i = -g_i, dC_i/dx_(i+1) = g_i.
    double v = 0.0;
    for (const int j : {s.seg, s.seg + 1}) {
      if (j == i) v -= ch.grad[i].dot(apply_w(*ch.cs, j, s.jac(j, n)));
      if (j == i + 1) v += ch.grad[i].dot(apply_w(*ch.cs, j, s.jac(j, n)));
    }
    s.b[q] = v;
    column[i] = v;
  }
  ch.solve(column, s.z);
}

double b_dot(const Side& s, const std::vector<double>& v) {
  double sum = 0.0;
  for (int q = 0; q < 3; ++q) {
    const int i = s.seg - 1 + q;
    if (i >= 0 && i < static_cast<int>(v.size())) sum += s.b[q] * v[i];
  }
  return sum;
}

}  // namespace

// The chains and contacts of the last joint step, kept by the workspace: their buffers are
// reused, a chain's entry by the next chain that takes its place.
struct JointWork {
  std::vector<Chain> chains;
  std::vector<Contact> contacts;
};
void free_scratch(JointWork* p) {
  delete p;
}

namespace {

// The joint step over the workspace's chains and contacts, in its steps: the chains and contacts
// the touches name, the chains' constraints measured, then up to kSolves solves (the chains'
// rows and the contacts' Schur complement, the contacts' multipliers, the chains' and the step
// they take, the segments in the system changed), the step checked and taken.
struct JointStep {
  const Model& model;
  State& state;
  std::vector<FlierScratch>& scratch;
  std::vector<Chain>& chains;
  std::vector<Contact>& contacts;
  std::size_t used = 0;  // chains[0, used) are this step's
  int m = 0;             // contacts
  Eigen::MatrixXd S;
  std::vector<double> rhs, lambda;

  JointStep(const Model& mo, State& st, std::vector<FlierScratch>& sc, JointWork& work)
      : model(mo), state(st), scratch(sc), chains(work.chains), contacts(work.contacts) {}

  // The index of flier's chain in scratch slot `slot` among this step's, added if new; -1 for
  // a chain with no segments.
  int chain_index(int flier, int slot) {
    for (std::size_t k = 0; k < used; ++k) {
      if (chains[k].flier == flier && chains[k].slot == slot) return static_cast<int>(k);
    }
    ChainState* c = chain_of(state.fliers[flier], slot);
    if (!c || c->segments() < 1) return -1;
    if (chains.size() <= used) chains.emplace_back();
    Chain& ch = chains[used];
    ch.flier = flier;
    ch.slot = slot;
    ch.c = c;
    ch.cs = &scratch[flier].chains[slot];
    const FlierModel& fm = model.fliers[flier];
    FlierState& fs = state.fliers[flier];
    ch.ends = slot == 0                                   ? line_ends(fm, fs)
              : slot <= static_cast<int>(fs.tails.size()) ? tail_ends(fm, static_cast<std::size_t>(slot - 1))
                                                          : remnant_ends();
    ch.km = &fm.kite;
    ch.kite = &fs.kite;
    ch.ks = &scratch[flier].kite;
    return static_cast<int>(used++);
  }

  // The contacts of the fliers in `mask` that `touches` names; returns whether there are any.
  bool gather(const std::vector<LineTouch>& touches, const std::vector<std::uint8_t>& mask) {
    contacts.clear();
    for (const LineTouch& t : touches) {
      if (!mask[t.flier_a] || !mask[t.flier_b]) continue;
      const int a = chain_index(t.flier_a, t.slot_a), b = chain_index(t.flier_b, t.slot_b);
      if (a < 0 || b < 0) continue;
      Contact k;
      k.side[0].chain = a;
      k.side[0].seg = t.seg_a;
      k.side[0].t = t.t;
      k.side[0].sign = -1.0;
      k.side[1].chain = b;
      k.side[1].seg = t.seg_b;
      k.side[1].t = t.u;
      k.side[1].sign = 1.0;
      k.n = t.n;
      const ChainState& ca = *chains[a].c;
      const ChainState& cb = *chains[b].c;
      const Vec3 pa = (1.0 - t.t) * ca.x[t.seg_a] + t.t * ca.x[t.seg_a + 1];
      const Vec3 pb = (1.0 - t.u) * cb.x[t.seg_b] + t.u * cb.x[t.seg_b + 1];
      k.value = t.n.dot(pb - pa) - t.r_sum_m;
      contacts.push_back(k);
    }
    m = static_cast<int>(contacts.size());
    return m > 0;
  }

  // Each chain's segments: their unit directions, how far each is off its length, and which are
  // taut enough to be in the system.
  void measure() {
    for (std::size_t k = 0; k < used; ++k) {
      Chain& ch = chains[k];
      const int n = ch.segments();
      ch.grad.resize(n);
      ch.value.resize(n);
      ch.row.resize(n);
      for (int i = 0; i < n; ++i) {
        const Vec3 e = ch.c->x[i + 1] - ch.c->x[i];
        const double len = e.norm();
        ch.grad[i] = len > 0.0 ? Vec3(e / len) : Vec3::Zero();
        ch.value[i] = len - ch.c->rest_m[i];
        ch.row[i] = len > ch.c->rest_m[i] * (1.0 - kSlackStrain);
      }
    }
  }

  // The chains' rows and their answers, and S = J_c W J_c^T - B^T A^-1 B with its right-hand
  // side C_c - B^T A^-1 C.
  void assemble() {
    for (std::size_t k = 0; k < used; ++k) set_up_rows(chains[k]);
    for (Contact& k : contacts) {
      for (Side& s : k.side) couple(chains[s.chain], s, k.n);
    }
    // S = J_c W J_c^T - B^T A^-1 B and its right-hand side C_c - B^T A^-1 C.
    for (int a = 0; a < m; ++a) {
      rhs[a] = contacts[a].value;
      for (const Side& s : contacts[a].side) rhs[a] -= b_dot(s, chains[s.chain].y);
      for (int b = a; b < m; ++b) {
        double v = 0.0;
        for (const Side& sa : contacts[a].side) {
          for (const Side& sb : contacts[b].side) {
            if (sa.chain != sb.chain) continue;
            const ChainScratch& cs = *chains[sa.chain].cs;
            for (const int j : {sa.seg, sa.seg + 1}) {
              if (j == sb.seg || j == sb.seg + 1) {
                v += sa.jac(j, contacts[a].n).dot(apply_w(cs, j, sb.jac(j, contacts[b].n)));
              }
            }
            v -= b_dot(sa, sb.z);
          }
        }
        S(a, b) = S(b, a) = v;
      }
    }
  }

  void solve_contacts() {
    // The contacts may only push apart: lambda <= 0 with C_c + ... >= 0.
    std::fill(lambda.begin(), lambda.end(), 0.0);
    for (int sweep = 0; sweep < kSweeps; ++sweep) {
      for (int a = 0; a < m; ++a) {
        if (!(S(a, a) > 0.0)) continue;
        double r = rhs[a];
        for (int b = 0; b < m; ++b) r -= S(a, b) * lambda[b];
        lambda[a] = std::min(0.0, lambda[a] + r / S(a, a));
      }
    }
  }

  // Returns whether a segment joined or left the system (then the step is solved again, unless
  // this was the last solve).
  bool chain_steps(bool last_solve) {
    // The chains' multipliers, mu = A^-1 (C - B lambda), and the step they take, -W J^T (mu,
    // lambda). The segments of each chain are then those a rope's would be: a segment whose
    // pull over the substep would become a push leaves the system, one outside it that the step
    // would stretch joins, and the step is solved again.
    for (std::size_t k = 0; k < used; ++k) chains[k].mu = chains[k].y;
    for (int a = 0; a < m; ++a) {
      for (const Side& s : contacts[a].side) {
        std::vector<double>& mu = chains[s.chain].mu;
        for (std::size_t i = 0; i < mu.size(); ++i) mu[i] -= s.z[i] * lambda[a];
      }
    }
    bool changed = false;
    for (std::size_t k = 0; k < used; ++k) {
      Chain& ch = chains[k];
      const int n = ch.segments();
      std::vector<Vec3>& pull = ch.dx;
      pull.assign(n + 1, Vec3::Zero());
      for (int i = 0; i < n; ++i) {
        if (!ch.row[i]) continue;
        pull[i] -= ch.grad[i] * ch.mu[i];
        pull[i + 1] += ch.grad[i] * ch.mu[i];
      }
      for (int a = 0; a < m; ++a) {
        for (const Side& s : contacts[a].side) {
          if (s.chain != static_cast<int>(k)) continue;
          for (const int j : {s.seg, s.seg + 1}) pull[j] += s.jac(j, contacts[a].n) * lambda[a];
        }
      }
      for (int j = 0; j <= n; ++j) ch.dx[j] = -apply_w(*ch.cs, j, pull[j]);
      if (last_solve) continue;
      for (int i = 0; i < n; ++i) {
        if (ch.row[i] && ch.mu[i] < -ch.cs->impulse_sum[i]) {
          ch.row[i] = 0;
          changed = true;
        } else if (!ch.row[i] && ch.value[i] + ch.grad[i].dot(ch.dx[i + 1] - ch.dx[i]) > 0.0) {
          ch.row[i] = 1;
          changed = true;
        }
      }
    }
    return changed;
  }

  bool step_is_sane() const {
    // A linear step moves the nodes about as far as the constraints are off. One that would move
    // them much further comes from a system near singular (a line held straight at both ends: no
    // step can shorten it) and is not taken; the rounds' projection and contacts go on as they
    // would without it.
    double off_m = 0.0;
    for (const Contact& k : contacts) off_m = std::max(off_m, std::abs(k.value));
    for (std::size_t k = 0; k < used; ++k) {
      for (int i = 0; i < chains[k].segments(); ++i) off_m = std::max(off_m, std::abs(chains[k].value[i]));
    }
    for (std::size_t k = 0; k < used; ++k) {
      for (const Vec3& d : chains[k].dx) {
        if (!(d.norm() <= kMostMovedPerOff * off_m)) return false;  // also where it is not finite
      }
    }
    return true;
  }

  void apply() {
    for (std::size_t k = 0; k < used; ++k) {
      Chain& ch = chains[k];
      const int n = ch.segments();
      for (int j = 0; j <= n; ++j) ch.c->x[j] += ch.dx[j];
      if (ch.ks->inv_mass > 0.0) {
        const Vec3 lever = ch.kite->q * ch.ends.kite_point_body;
        if (ch.ends.first_on_kite && ch.row[0] && ch.mu[0] != 0.0) {
          apply_kite_correction(*ch.km, *ch.kite, *ch.ks, lever, ch.grad[0] * ch.mu[0]);
        }
        if (ch.ends.last_on_kite && ch.row[n - 1] && ch.mu[n - 1] != 0.0) {
          apply_kite_correction(*ch.km, *ch.kite, *ch.ks, lever, -ch.grad[n - 1] * ch.mu[n - 1]);
        }
        attach_to_kite(ch.ends, *ch.kite, *ch.ks, *ch.c);
      }
      // What each segment pulled, for the tensions and the projection's bound; a row the last
      // solve still had pushing counts as giving back what it had pulled, no more.
      for (int i = 0; i < n; ++i) {
        if (ch.row[i]) ch.cs->impulse_sum[i] += std::max(ch.mu[i], -ch.cs->impulse_sum[i]);
      }
    }
  }
};

}  // namespace

void project_touching_chains(const Model& model, State& state, std::vector<FlierScratch>& scratch,
                             const std::vector<LineTouch>& touches, const std::vector<std::uint8_t>& mask,
                             ContactWork& work) {
  JointStep step(model, state, scratch, work.joint.get());
  if (!step.gather(touches, mask)) return;
  step.measure();
  step.S.resize(step.m, step.m);
  step.rhs.resize(step.m);
  step.lambda.resize(step.m);
  for (int solve = 0; solve < kSolves; ++solve) {
    step.assemble();
    step.solve_contacts();
    if (!step.chain_steps(solve + 1 == kSolves)) break;
  }
  if (step.step_is_sane()) step.apply();
}

}  // namespace kenka::detail
