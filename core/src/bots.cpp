// Bot controllers (issue #4). Each reads a `View`: what a player on the field could know.
#include "kenka/bots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "kenka/rng.hpp"

namespace kenka {

bool parse_bot_kind(const std::string& name, BotKind& out) {
  if (name == "flier") {
    out = BotKind::Flier;
  } else if (name == "fighter") {
    out = BotKind::Fighter;
  } else if (name == "chaos") {
    out = BotKind::Chaos;
  } else {
    return false;
  }
  return true;
}

const char* bot_name(BotKind kind) {
  switch (kind) {
    case BotKind::Flier:
      return "flier";
    case BotKind::Fighter:
      return "fighter";
    case BotKind::Chaos:
      return "chaos";
  }
  return "?";
}

namespace {

// What a player knows: its body, its kite, the pull on its hand, the others' kites and lines
// as seen, the field's edge and the clock.
struct View {
  Vec2 body;
  Vec3 hand, kite, kite_v;
  double line_m = 0.0, tension_n = 0.0, elevation_deg = 0.0;
  bool own_down = false;
  Vec2 downwind;  // from the hand toward the kite, on the ground
  Vec2 field_lo, field_hi;
  double t_s = 0.0;
  double top_speed = 6.0, max_reel = 5.0, max_line = 1000.0;
};

View view_of(const Model& m, const State& s, int i) {
  View v;
  const FlierState& f = s.fliers[i];
  v.body = s.players[i].x;
  v.hand = f.hand;
  v.kite = f.kite.x;
  v.kite_v = f.kite.v;
  v.line_m = f.line.length_m();
  v.tension_n = hand_tension_n(f);
  v.elevation_deg = elevation_deg(f);
  v.own_down = f.line_cut || (i < static_cast<int>(s.progress.down.size()) && s.progress.down[i]);
  Vec2 d = (f.kite.x - f.hand).head<2>();
  v.downwind = d.norm() > 1e-6 ? Vec2(d / d.norm()) : Vec2(1.0, 0.0);
  v.field_lo = m.ground_players.lo;
  v.field_hi = m.ground_players.hi;
  v.t_s = static_cast<double>(s.tick) * m.dt_s;
  v.top_speed = m.ground_players.players[i].top_speed_m_s;
  v.max_reel = m.fliers[i].max_reel_m_s;
  v.max_line = m.fliers[i].max_line_m;
  return v;
}

Vec2 clamp_speed(const Vec2& v, double top) {
  return v.norm() > top ? Vec2(v * (top / v.norm())) : v;
}

// Keeps a body a few metres inside the field: a walk toward the edge is turned back.
Vec2 keep_inside(const View& v, Vec2 walk) {
  constexpr double kMargin_m = 5.0;
  for (int a = 0; a < 2; ++a) {
    if (v.body[a] < v.field_lo[a] + kMargin_m) walk[a] = std::max(walk[a], 1.0);
    if (v.body[a] > v.field_hi[a] - kMargin_m) walk[a] = std::min(walk[a], -1.0);
  }
  return walk;
}

// The flier: holds its kite at a target elevation. A kite sinking in a lull gets airspeed from
// its flier backing away upwind (the classic launch and rescue); one above the target is
// eased back toward the flier's stand. No line out or in.
PlayerInput flier(const View& v, const BotSettings& b, const Vec2& home) {
  PlayerInput in;
  if (v.own_down) return in;
  const double error_deg = b.target_elevation_deg - v.elevation_deg;
  // Elevation rate from the kite's velocity across the line (positive: climbing).
  const Vec3 d = v.kite - v.hand;
  const Vec3 up_across = (Vec3(0, 0, 1) - d.normalized() * d.normalized().z()).normalized();
  const double rate_deg_s = v.kite_v.dot(up_across) / std::max(d.norm(), 1.0) * kDegPerRad;
  const double back = 0.12 * error_deg - 0.08 * rate_deg_s;  // m/s upwind
  Vec2 walk = -std::clamp(back, -1.0, 4.0) * v.downwind;
  // Drift home slowly so that a flier does not wander off its stand.
  walk += 0.3 * (home - v.body);
  in.walk_m_s = keep_inside(v, clamp_speed(walk, v.top_speed));
  return in;
}

// Where the segment p0 + t r crosses each of n segments q0 + u e as seen from above: t and u for
// each, and pass[c] = 1 where both lie in [0, 1] (and the two are not parallel). No branches, so
// that the compiler does several segments at a time; each value is the plain formula's.
// (The plain loop below is what runs without AVX2, and on the last few segments with it.)
struct Segments2 {
  std::vector<double> qx, qy, ex, ey;
};
[[gnu::always_inline]] inline void crossings_kernel(const Segments2& q, int c, int n, double p0x, double p0y, double rx,
                                                    double ry, double* t_out, double* u_out, std::int64_t* pass) {
  const double *qx = q.qx.data(), *qy = q.qy.data(), *ex = q.ex.data(), *ey = q.ey.data();
  for (; c < n; ++c) {
    const double den = rx * ey[c] - ry * ex[c];
    const double wx = qx[c] - p0x, wy = qy[c] - p0y;
    const double t = (wx * ey[c] - wy * ex[c]) / den, u = (wx * ry - wy * rx) / den;
    t_out[c] = t;
    u_out[c] = u;
    pass[c] = !(std::abs(den) < 1e-12) & !(t < 0.0) & !(t > 1.0) & !(u < 0.0) & !(u > 1.0);
  }
}
void crossings_plain(const Segments2& q, int n, double p0x, double p0y, double rx, double ry, double* t, double* u,
                     std::int64_t* pass) {
  crossings_kernel(q, 0, n, p0x, p0y, rx, ry, t, u, pass);
}
#if defined(__x86_64__) && defined(__GNUC__)
// The same four segments at a time in AVX2: each lane does the plain formula's operations in its
// order (no fused multiply-add), so the same values and decisions.
__attribute__((target("avx2"))) void crossings_avx2(const Segments2& q, int n, double p0x, double p0y, double rx,
                                                    double ry, double* t_out, double* u_out, std::int64_t* pass) {
  const __m256d vrx = _mm256_set1_pd(rx), vry = _mm256_set1_pd(ry), px = _mm256_set1_pd(p0x), py = _mm256_set1_pd(p0y);
  const __m256d tiny = _mm256_set1_pd(1e-12), zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d sign = _mm256_set1_pd(-0.0);
  int c = 0;
  for (; c + 4 <= n; c += 4) {
    const __m256d ex = _mm256_loadu_pd(q.ex.data() + c), ey = _mm256_loadu_pd(q.ey.data() + c);
    const __m256d den = _mm256_sub_pd(_mm256_mul_pd(vrx, ey), _mm256_mul_pd(vry, ex));
    const __m256d wx = _mm256_sub_pd(_mm256_loadu_pd(q.qx.data() + c), px);
    const __m256d wy = _mm256_sub_pd(_mm256_loadu_pd(q.qy.data() + c), py);
    const __m256d t = _mm256_div_pd(_mm256_sub_pd(_mm256_mul_pd(wx, ey), _mm256_mul_pd(wy, ex)), den);
    const __m256d u = _mm256_div_pd(_mm256_sub_pd(_mm256_mul_pd(wx, vry), _mm256_mul_pd(wy, vrx)), den);
    _mm256_storeu_pd(t_out + c, t);
    _mm256_storeu_pd(u_out + c, u);
    __m256d ok = _mm256_cmp_pd(_mm256_andnot_pd(sign, den), tiny, _CMP_NLT_UQ);
    ok = _mm256_and_pd(ok, _mm256_cmp_pd(t, zero, _CMP_NLT_UQ));
    ok = _mm256_and_pd(ok, _mm256_cmp_pd(t, one, _CMP_NGT_UQ));
    ok = _mm256_and_pd(ok, _mm256_cmp_pd(u, zero, _CMP_NLT_UQ));
    ok = _mm256_and_pd(ok, _mm256_cmp_pd(u, one, _CMP_NGT_UQ));
    const int bits = _mm256_movemask_pd(ok);
    for (int l = 0; l < 4; ++l) pass[c + l] = (bits >> l) & 1;
  }
  crossings_kernel(q, c, n, p0x, p0y, rx, ry, t_out, u_out, pass);  // the last few
}
#endif
void crossings(const Segments2& q, int n, double p0x, double p0y, double rx, double ry, double* t, double* u,
               std::int64_t* pass) {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return crossings_avx2(q, n, p0x, p0y, rx, ry, t, u, pass);
#endif
  crossings_plain(q, n, p0x, p0y, rx, ry, t, u, pass);
}

// The fighter: picks the nearest opponent kite still flying, moves its own line onto that
// kite's line and saws: the hand pulls and eases along its line while line is paid out
// through the contact, so its own wear spreads along its line while the opponent's, held
// still, wears at one spot.
PlayerInput fighter(const Model& m, const State& s, int self, const View& v, const Vec2& home) {
  PlayerInput in;
  if (v.own_down) return in;
  // The target.
  int target = -1;
  double best = 1e30;
  for (int j = 0; j < static_cast<int>(s.fliers.size()); ++j) {
    if (j == self) continue;
    const bool down = s.fliers[j].line_cut || (j < static_cast<int>(s.progress.down.size()) && s.progress.down[j]);
    if (down) continue;
    const bool team_mate = m.rules.teams && m.ground_players.players[j].team == m.ground_players.players[self].team;
    if (team_mate) continue;
    const double dist = (s.fliers[j].kite.x - v.kite).norm();
    if (dist < best) best = dist, target = j;
  }
  if (target < 0) return flier(v, BotSettings{}, home);
  const ChainState& mine = s.fliers[self].line;
  const ChainState& theirs = s.fliers[target].line;
  const double r_sum = 0.5 * (m.fliers[self].line.width_m + m.fliers[target].line.width_m);
  const Vec2 own_downwind = v.downwind;
  // Where the two lines cross as seen from above, and how far apart they are there in height
  // (a flier sees that one line passes over the other).
  bool crossing = false;
  double dz = 0.0, best_gap = 1e30;
  const int n = theirs.segments();
  thread_local Segments2 q;
  thread_local std::vector<double> t_of, u_of;
  thread_local std::vector<std::int64_t> pass;
  for (std::vector<double>* v : {&q.qx, &q.qy, &q.ex, &q.ey, &t_of, &u_of}) v->resize(n);
  pass.resize(n);
  for (int c = 0; c < n; ++c) {
    q.qx[c] = theirs.x[c].x();
    q.qy[c] = theirs.x[c].y();
    q.ex[c] = theirs.x[c + 1].x() - theirs.x[c].x();
    q.ey[c] = theirs.x[c + 1].y() - theirs.x[c].y();
  }
  for (int a = 0; a < mine.segments(); ++a) {
    const Vec2 p0 = mine.x[a].head<2>(), p1 = mine.x[a + 1].head<2>();
    const Vec2 r = p1 - p0;
    crossings(q, n, p0.x(), p0.y(), r.x(), r.y(), t_of.data(), u_of.data(), pass.data());
    for (int c = 0; c < n; ++c) {
      if (!pass[c]) continue;
      const double t = t_of[c], u = u_of[c];
      const double z_mine = mine.x[a].z() + t * (mine.x[a + 1].z() - mine.x[a].z());
      const double z_theirs = theirs.x[c].z() + u * (theirs.x[c + 1].z() - theirs.x[c].z());
      if (std::abs(z_mine - z_theirs) < best_gap) {
        best_gap = std::abs(z_mine - z_theirs);
        dz = z_mine - z_theirs;
        crossing = true;
      }
    }
  }
  Vec2 walk = Vec2::Zero();
  const double strength = m.fliers[self].line.breaking_load_n;
  if (!crossing) {
    // Step over to the far side of the target's line, a little upwind of its flier (so that
    // one's own line, starting further back, passes over the other), going round the flier.
    const Vec2 ht = s.fliers[target].hand.head<2>(), kt = s.fliers[target].kite.x.head<2>();
    const Vec2 dt = (kt - ht).normalized();
    const Vec2 left(-dt.y(), dt.x());
    const double kite_side = (v.kite.head<2>() - ht).dot(left) >= 0.0 ? 1.0 : -1.0;
    // As far across as the kites are apart, so that the lines cross about halfway up rather
    // than at the fliers' hands.
    const double kites_apart = std::abs((v.kite.head<2>() - kt).dot(left));
    const Vec2 goal = ht - kite_side * std::clamp(kites_apart + 2.0, 4.0, 15.0) * left - 2.0 * dt;
    walk = clamp_speed(1.5 * (goal - v.body), 3.0);
    in.reel_rate_m_s = 0.0;
  } else if (best_gap > r_sum + 0.05) {
    // Bring one's own line down onto the other: stepping toward the other flier's row (downwind)
    // lowers one's line where it crosses, stepping back raises it.
    const double speed = std::clamp(0.5 * std::abs(dz), 0.3, 1.5);
    walk = (dz > 0.0 ? speed : -speed) * own_downwind;
  } else {
    // Saw: stand and press gently, and pull line in and let it out again through the contact
    // (the reel at up to 3 m/s, every 2 s, a little more out than in: the fighters' pull and
    // let-out), so that one's own line slides along itself while the crossing stays where it
    // is on the other line.
    const double phase = std::sin(2.0 * kPi * 0.5 * v.t_s);
    walk = (dz > 0.0 ? 0.2 : -0.2) * own_downwind;
    in.reel_rate_m_s = std::min(3.0, v.max_reel) * phase + 0.3;
    if (v.line_m > 0.95 * v.max_line) in.reel_rate_m_s = std::min(in.reel_rate_m_s, 0.0);
  }
  // Never pull a line near its strength: walk toward the kite and let line out instead.
  if (v.tension_n > 0.5 * strength) {
    walk = 1.5 * v.downwind;
    in.reel_rate_m_s = std::max(in.reel_rate_m_s, 1.0);
  }
  in.walk_m_s = keep_inside(v, clamp_speed(walk, v.top_speed));
  in.workspace_m = in.workspace_m.cwiseMax(Vec3::Constant(-0.24)).cwiseMin(Vec3::Constant(0.24));
  return in;
}

// Chaos: random but valid inputs, a new choice every half second, seeded by the match seed, the
// player and the clock only.
PlayerInput chaos(const View& v, int self, std::uint64_t tick, double dt_s, const BotSettings& b) {
  const auto every = static_cast<std::uint64_t>(std::max(1.0, std::round(0.5 / dt_s)));
  Rng rng(b.seed * 0x9e3779b97f4a7c15ull + static_cast<std::uint64_t>(self) * 0x632be59bd9b4e019ull + tick / every);
  PlayerInput in;
  for (int a = 0; a < 3; ++a) in.workspace_m[a] = rng.uniform(-0.9, 0.9) * kWorkspaceHalf_m;
  const double angle = rng.uniform(0.0, 2.0 * kPi), speed = rng.uniform(0.0, v.top_speed);
  in.walk_m_s = keep_inside(v, Vec2(std::cos(angle), std::sin(angle)) * speed);
  in.reel_rate_m_s = rng.uniform(-0.9, 0.9) * v.max_reel;
  in.buttons = static_cast<std::uint32_t>(rng.next() & 0xffu);
  return in;
}

}  // namespace

PlayerInput bot_input(BotKind kind, const Model& model, const State& state, int player, const BotSettings& settings) {
  const View v = view_of(model, state, player);
  const Vec2 home = model.ground_players.players[player].home_m;
  PlayerInput in;
  switch (kind) {
    case BotKind::Flier:
      in = flier(v, settings, home);
      break;
    case BotKind::Fighter:
      in = fighter(model, state, player, v, home);
      break;
    case BotKind::Chaos:
      return chaos(v, player, state.tick, model.dt_s, settings);
  }
  // A hand on a device moves smoothly: at most 0.3 m/s in the workspace (1.5 m/s of the hand).
  const Vec3& was = state.players[player].workspace_m;
  Vec3 step_m = in.workspace_m - was;
  const double most = 0.3 * model.dt_s;
  if (step_m.norm() > most) step_m *= most / step_m.norm();
  in.workspace_m = was + step_m;
  return in;
}

}  // namespace kenka
