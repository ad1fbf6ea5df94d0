#include "kenka/state_check.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "flier/flier_stages.hpp"

namespace kenka {

namespace {

// Finite is not enough: a keyframe's wind of 3e10 m/s (found by the keyframe harness) passed
// as finite and hung the step. Bounds far beyond any state a match makes:
// the highest gust recorded, 113 m/s (WMO, Barrow Island, 1996), and the speed of sound, 343 m/s.
constexpr float kMostWind_m_s = 200.0f;
constexpr double kMostSpeed_m_s = 343.0;
// The wind's pressure is kept as p dt / rho, a velocity potential (m^2/s): 200 m/s across the
// largest arena, 10 km, is 2e6. A keyframe's 4e15 hung the projection that starts from it.
constexpr float kMostPotential_m2_s = 1e7f;

bool within(const std::vector<float>& f, float most) {
  for (float x : f)
    if (!(std::abs(x) <= most)) return false;
  return true;
}
bool nodes_within(const std::vector<Vec3>& x, double most) {
  for (const Vec3& p : x)
    if (!(p.cwiseAbs().maxCoeff() <= most)) return false;
  return true;
}

bool finite_floats(const std::vector<float>& f) {
  for (float x : f)
    if (!std::isfinite(x)) return false;
  return true;
}
bool finite_doubles(const std::vector<double>& f) {
  for (double x : f)
    if (!std::isfinite(x)) return false;
  return true;
}

std::string wind_problem(const Model& model, const WindGridState& w) {
  if (!model.wind.has_grid) {
    if (!w.u.empty() || !w.v.empty() || !w.w.empty() || !w.pressure.empty())
      return "wind: a grid where the match has none";
    return "";
  }
  const WindGridModel& g = model.wind.grid;
  const std::size_t nx = g.nx, ny = g.ny, nz = g.nz;
  if (w.u.size() != (nx + 1) * ny * nz || w.v.size() != nx * (ny + 1) * nz || w.w.size() != nx * ny * (nz + 1) ||
      w.pressure.size() != nx * ny * nz) {
    return "wind: its arrays are not the sizes of the match's " + std::to_string(nx) + " x " + std::to_string(ny) +
           " x " + std::to_string(nz) + " grid";
  }
  if (!finite_floats(w.u) || !finite_floats(w.v) || !finite_floats(w.w) || !finite_floats(w.pressure))
    return "wind: a velocity or pressure that is not finite";
  if (!within(w.u, kMostWind_m_s) || !within(w.v, kMostWind_m_s) || !within(w.w, kMostWind_m_s))
    return "wind: faster than 200 m/s";
  if (!within(w.pressure, kMostPotential_m2_s)) return "wind: a pressure beyond any the wind could make";
  if (!std::isfinite(w.time_s) || w.time_s < 0.0) return "wind: its clock is not a time";
  return "";
}

std::string chain_problem(const ChainState& c, bool may_be_empty) {
  if (c.x.empty() && may_be_empty) return "";
  if (c.x.size() < 2) return "fewer than 2 nodes";
  if (c.v.size() != c.x.size() || c.material_m.size() != c.x.size() || c.rest_m.size() + 1 != c.x.size())
    return "arrays of different lengths";
  if (!c.tension_n.empty() && c.tension_n.size() != c.rest_m.size()) return "tensions for another number of segments";
  if (!finite_doubles(c.rest_m) || !finite_doubles(c.material_m) || !finite_doubles(c.tension_n))
    return "a length, material coordinate or tension that is not finite";
  for (double r : c.rest_m)
    if (!(r > 0.0)) return "a segment whose rest length is not positive";
  // The chains are inextensible: the step leaves no segment more than about 1 % longer than its
  // rest length (retry.hpp, kLineBoundStrain), so twice it and a metre is far beyond any state a
  // match makes. A keyframe's 8 cm tail segment 3.5 km long (the keyframe harness) flung the
  // line to 1e29 m within a substep.
  for (std::size_t j = 0; j < c.rest_m.size(); ++j)
    if (!((c.x[j + 1] - c.x[j]).norm() <= 2.0 * c.rest_m[j] + 1.0))
      return "segment " + std::to_string(j + 1) + " stretched far beyond its length";
  return "";
}

std::string flier_problem(const Model& model, const FlierModel& fm, const FlierState& f, std::size_t fliers) {
  if (!detail::flier_finite(f)) return "a position, velocity or orientation that is not finite";
  // Inside the world the model bounds hand targets to, and slower than sound.
  const double far = model.world_limit_m;
  const auto chain_ok = [&](const ChainState& c) {
    return nodes_within(c.x, far) && nodes_within(c.v, kMostSpeed_m_s);
  };
  if (!(f.kite.x.cwiseAbs().maxCoeff() <= far) || !(f.hand.cwiseAbs().maxCoeff() <= far) ||
      !(f.kite.v.cwiseAbs().maxCoeff() <= kMostSpeed_m_s) || !(f.hand_v.cwiseAbs().maxCoeff() <= kMostSpeed_m_s) ||
      !chain_ok(f.line) || !chain_ok(f.remnant) || !std::all_of(f.tails.begin(), f.tails.end(), chain_ok))
    return "a position beyond the world's limit or a speed beyond sound's";
  if (std::abs(f.kite.q.norm() - 1.0) > 1e-6) return "the kite's orientation is not a unit quaternion";
  if (!std::isfinite(f.kite.spar_load_n) || !(f.kite.span_ratio > 0.0 && f.kite.span_ratio <= 2.0))
    return "the kite's spar load or span ratio is out of range";
  if (!f.hand.allFinite() || !f.hand_v.allFinite() || !std::isfinite(f.reel_material_m))
    return "the hand is not finite";
  if (std::string p = chain_problem(f.line, false); !p.empty()) return "line: " + p;
  if (std::string p = chain_problem(f.remnant, true); !p.empty()) return "cut-off rest of the line: " + p;
  if (f.tails.size() != fm.tails.size())
    return std::to_string(f.tails.size()) + " tails where its kite has " + std::to_string(fm.tails.size());
  for (std::size_t t = 0; t < f.tails.size(); ++t) {
    if (std::string p = chain_problem(f.tails[t], false); !p.empty()) return "tail " + std::to_string(t + 1) + ": " + p;
  }
  const double bins = fm.max_line_m / model.contacts.wear_bin_m + 2.0;
  for (const WearSpot& w : f.wear) {
    if (w.bin < 0 || static_cast<double>(w.bin) > bins) return "a wear spot beyond the line's end";
    if (!(w.worn_m3 >= 0.0) || !std::isfinite(w.worn_m3)) return "a wear spot's volume is not a volume";
    if (w.last_cutter < -1 || w.last_cutter >= static_cast<int>(fliers)) return "a wear spot names no flier";
  }
  if (f.overload_ticks < 0) return "a negative overload count";
  return "";
}

}  // namespace

std::string state_problem(const Model& model, const State& s) {
  if (std::string p = wind_problem(model, s.wind); !p.empty()) return p;
  const std::size_t fliers = model.fliers.size();
  if (s.fliers.size() != fliers)
    return std::to_string(s.fliers.size()) + " fliers where the match has " + std::to_string(fliers);
  for (std::size_t i = 0; i < fliers; ++i) {
    if (std::string p = flier_problem(model, model.fliers[i], s.fliers[i], fliers); !p.empty())
      return "flier " + std::to_string(i) + ": " + p;
  }
  for (const Hook& h : s.contacts.hooks) {
    const auto chain_ok = [&](int flier, int chain) {
      return flier >= 0 && flier < static_cast<int>(fliers) && chain >= -1 &&
             chain <= static_cast<int>(s.fliers[flier].tails.size());
    };
    if (!chain_ok(h.flier_a, h.chain_a) || !chain_ok(h.flier_b, h.chain_b)) return "a crossing names no line";
    if (!std::isfinite(h.s_a_m) || !std::isfinite(h.s_b_m) || (h.side != 1 && h.side != -1) || h.since_tick > s.tick)
      return "a crossing's place, side or start is out of range";
  }
  const GroundModel2D& g = model.ground_players;
  if (s.players.size() != g.players.size())
    return std::to_string(s.players.size()) + " players where the match has " + std::to_string(g.players.size());
  for (std::size_t i = 0; i < s.players.size(); ++i) {
    const PlayerState& p = s.players[i];
    const std::string who = "player " + std::to_string(i);
    if (!p.x.allFinite() || !p.v.allFinite() || !p.workspace_m.allFinite()) return who + ": not finite";
    if (g.enabled && ((p.x.array() < g.lo.array()).any() || (p.x.array() > g.hi.array()).any()))
      return who + ": outside the arena";
    if (p.workspace_m.cwiseAbs().maxCoeff() > kWorkspaceHalf_m) return who + ": a hand beyond the device's reach";
  }
  const MatchProgress& m = s.progress;
  if ((!m.score.empty() && m.score.size() != s.players.size()) ||
      (!m.down.empty() && m.down.size() != s.players.size()))
    return "a score for another number of players";
  if (!finite_doubles(m.score)) return "a score that is not finite";
  return "";
}

}  // namespace kenka
