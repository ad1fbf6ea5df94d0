// The whole State as bytes and back: a replay's keyframes (docs/replay-format.md, "The State").
#include <string>

#include "io/binary_codec.hpp"
#include "kenka/replay.hpp"

namespace kenka {

using detail::BinaryIn;
using detail::BinaryOut;

namespace {

void put_chain(BinaryOut& o, const ChainState& c) {
  o.u64(c.x.size());
  for (const auto& p : c.x) o.vec3(p);
  for (const auto& p : c.v) o.vec3(p);
  o.u64(c.rest_m.size());
  for (double r : c.rest_m) o.f64(r);
  for (double m : c.material_m) o.f64(m);
  o.u64(c.tension_n.size());
  for (double t : c.tension_n) o.f64(t);
}

ChainState get_chain(BinaryIn& in) {
  ChainState c;
  const std::uint64_t nodes = in.count(48);
  c.x.resize(nodes);
  c.v.resize(nodes);
  for (auto& p : c.x) p = in.vec3();
  for (auto& p : c.v) p = in.vec3();
  const std::uint64_t segs = in.count(8);
  if (segs + 1 != nodes && !(segs == 0 && nodes == 0)) in.fail("a chain's segments do not match its nodes");
  c.rest_m.resize(segs);
  for (double& r : c.rest_m) r = in.f64();
  c.material_m.resize(nodes);
  for (double& m : c.material_m) m = in.f64();
  c.tension_n.resize(in.count(8));
  for (double& t : c.tension_n) t = in.f64();
  return c;
}

}  // namespace

std::string serialize_state(const State& s) {
  BinaryOut o;
  o.u64(s.tick);
  o.f32s(s.wind.u);
  o.f32s(s.wind.v);
  o.f32s(s.wind.w);
  o.f32s(s.wind.pressure);
  o.u64(s.wind.steps);
  o.f64(s.wind.time_s);
  o.u64(s.fliers.size());
  for (const FlierState& f : s.fliers) {
    const KiteBodyState& k = f.kite;
    o.vec3(k.x);
    o.vec3(k.v);
    o.f64(k.q.w());
    o.f64(k.q.x());
    o.f64(k.q.y());
    o.f64(k.q.z());
    o.vec3(k.w_body);
    o.f64(k.spar_load_n);
    o.f64(k.span_ratio);
    o.f64(k.angle_of_attack_deg);
    put_chain(o, f.line);
    o.u64(f.tails.size());
    for (const auto& t : f.tails) put_chain(o, t);
    o.vec3(f.hand);
    o.vec3(f.hand_v);
    o.f64(f.reel_material_m);
    o.u8(f.line_cut ? 1 : 0);
    put_chain(o, f.remnant);
    o.u64(f.wear.size());
    for (const WearSpot& w : f.wear) {
      o.i64(w.bin);
      o.f64(w.worn_m3);
      o.i32(w.last_cutter);
    }
    o.i32(f.overload_ticks);
  }
  o.u64(s.contacts.hooks.size());
  for (const Hook& h : s.contacts.hooks) {
    o.i32(h.flier_a);
    o.i32(h.chain_a);
    o.i32(h.flier_b);
    o.i32(h.chain_b);
    o.f64(h.s_a_m);
    o.f64(h.s_b_m);
    o.i32(h.side);
    o.u64(h.since_tick);
  }
  o.u64(s.players.size());
  for (const PlayerState& p : s.players) {
    o.vec2(p.x);
    o.vec2(p.v);
    o.vec3(p.workspace_m);
    o.u8(p.connected ? 1 : 0);
  }
  o.u8(s.progress.started ? 1 : 0);
  o.u8(s.progress.over ? 1 : 0);
  o.u64(s.progress.score.size());
  for (double x : s.progress.score) o.f64(x);
  o.u64(s.progress.down.size());
  for (auto d : s.progress.down) o.u8(d);
  return o.b;
}

State deserialize_state(const std::string& bytes, const std::string& source) {
  BinaryIn in{bytes, 0, source};
  State s;
  s.tick = in.u64();
  s.wind.u = in.f32s();
  s.wind.v = in.f32s();
  s.wind.w = in.f32s();
  s.wind.pressure = in.f32s();
  s.wind.steps = in.u64();
  s.wind.time_s = in.f64();
  s.fliers.resize(in.count(100));
  for (FlierState& f : s.fliers) {
    KiteBodyState& k = f.kite;
    k.x = in.vec3();
    k.v = in.vec3();
    const double w = in.f64(), x = in.f64(), y = in.f64(), z = in.f64();
    k.q = Quat(w, x, y, z);
    k.w_body = in.vec3();
    k.spar_load_n = in.f64();
    k.span_ratio = in.f64();
    k.angle_of_attack_deg = in.f64();
    f.line = get_chain(in);
    f.tails.resize(in.count(24));
    for (auto& t : f.tails) t = get_chain(in);
    f.hand = in.vec3();
    f.hand_v = in.vec3();
    f.reel_material_m = in.f64();
    f.line_cut = in.u8() != 0;
    f.remnant = get_chain(in);
    std::vector<WearSpot> spots(in.count(20));
    for (WearSpot& w : spots) {
      w.bin = in.i64();
      w.worn_m3 = in.f64();
      w.last_cutter = in.i32();
    }
    if (!f.wear.assign(std::move(spots))) in.fail("a line's wear spots are not in order of their bins");
    f.overload_ticks = in.i32();
  }
  s.contacts.hooks.resize(in.count(44));
  for (Hook& h : s.contacts.hooks) {
    h.flier_a = in.i32();
    h.chain_a = in.i32();
    h.flier_b = in.i32();
    h.chain_b = in.i32();
    h.s_a_m = in.f64();
    h.s_b_m = in.f64();
    h.side = in.i32();
    h.since_tick = in.u64();
  }
  s.players.resize(in.count(57));
  for (PlayerState& p : s.players) {
    p.x = in.vec2();
    p.v = in.vec2();
    p.workspace_m = in.vec3();
    p.connected = in.u8() != 0;
  }
  s.progress.started = in.u8() != 0;
  s.progress.over = in.u8() != 0;
  s.progress.score.resize(in.count(8));
  for (double& x : s.progress.score) x = in.f64();
  s.progress.down.resize(in.count(1));
  for (auto& d : s.progress.down) d = in.u8();
  if (in.at != bytes.size()) in.fail("bytes left over after the state");
  return s;
}

}  // namespace kenka
