#include <cstring>

#include "kenka/world.hpp"
#include "platform/fnv1a.hpp"

namespace kenka {

namespace {

struct Hasher : Fnv1a {
  void num(double d) {
    if (d == 0.0) d = 0.0;  // +0 and -0 hash alike
    std::uint64_t u;
    std::memcpy(&u, &d, sizeof u);
    bytes(&u, sizeof u);
  }
  void vec(const Vec3& v) {
    num(v.x());
    num(v.y());
    num(v.z());
  }
  void chain(const ChainState& c) {
    const std::uint64_t n = c.x.size();
    bytes(&n, sizeof n);
    for (const auto& p : c.x) vec(p);
    for (const auto& p : c.v) vec(p);
    for (double r : c.rest_m) num(r);
    for (double r : c.material_m) num(r);
  }
};

}  // namespace

std::uint64_t state_hash(const State& s) {
  Hasher f;
  f.bytes(&s.tick, sizeof s.tick);
  const std::uint64_t wind = s.wind.u.empty() ? 0 : wind_state_hash(s.wind);
  f.bytes(&wind, sizeof wind);
  for (const auto& fl : s.fliers) {
    const auto& k = fl.kite;
    f.vec(k.x);
    f.vec(k.v);
    f.num(k.q.w());
    f.num(k.q.x());
    f.num(k.q.y());
    f.num(k.q.z());
    f.vec(k.w_body);
    f.num(k.spar_load_n);
    f.num(k.span_ratio);
    f.chain(fl.line);
    for (const auto& t : fl.tails) f.chain(t);
    f.vec(fl.hand);
    f.vec(fl.hand_v);
    f.num(fl.reel_material_m);
    // The fight's parts only where present, so that a lone flier hashes as it always has.
    if (fl.line_cut) {
      f.bytes("cut", 3);
      f.chain(fl.remnant);
    }
    if (fl.overload_ticks != 0) f.bytes(&fl.overload_ticks, sizeof fl.overload_ticks);
    for (const auto& w : fl.wear) {
      f.bytes(&w.bin, sizeof w.bin);
      f.num(w.worn_m3);
      f.bytes(&w.last_cutter, sizeof w.last_cutter);
    }
  }
  for (const auto& hk : s.contacts.hooks) {
    const int ids[5] = {hk.flier_a, hk.chain_a, hk.flier_b, hk.chain_b, hk.side};
    f.bytes(ids, sizeof ids);
    f.num(hk.s_a_m);
    f.num(hk.s_b_m);
    f.bytes(&hk.since_tick, sizeof hk.since_tick);
  }
  for (const auto& p : s.players) {
    f.num(p.x.x());
    f.num(p.x.y());
    f.num(p.v.x());
    f.num(p.v.y());
    f.vec(p.workspace_m);
    f.bytes(&p.connected, sizeof p.connected);
  }
  if (s.progress.started) {
    const std::uint8_t flags[2] = {s.progress.started, s.progress.over};
    f.bytes(flags, sizeof flags);
    for (double x : s.progress.score) f.num(x);
    for (auto d : s.progress.down) f.bytes(&d, sizeof d);
  }
  return f.h;
}

Vec3 bridle_world(const FlierModel& flier, const KiteBodyState& kite) {
  return kite.x + kite.q * flier.kite.bridle_body;
}

double hand_tension_n(const FlierState& flier) {
  return flier.line.tension_n.empty() ? 0.0 : flier.line.tension_n.front();
}

double elevation_deg(const FlierState& flier) {
  const Vec3 d = flier.kite.x - flier.hand;
  return std::atan2(d.z(), std::hypot(d.x(), d.y())) * kDegPerRad;
}

}  // namespace kenka
