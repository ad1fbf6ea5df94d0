#include "snapshot_codec.hpp"

#include <algorithm>
#include <cmath>

#include "dds_util.hpp"

namespace kenka::net {

namespace {

std::int16_t q16(double v, double unit, bool& saturated) {
  const double q = std::round(v / unit);
  if (!(q >= -32767.0 && q <= 32767.0)) {
    saturated = true;
    return q > 0.0 ? 32767 : -32767;  // NaN too goes to a bound, flagged
  }
  return static_cast<std::int16_t>(q);
}

std::uint16_t qu16(double v, double unit) {
  const double q = std::round(v / unit);
  if (!(q >= 0.0)) return 0;
  return static_cast<std::uint16_t>(std::min(q, 65535.0));
}

void put_pos(std::int16_t* dst, const Vec3& p, const Vec3& origin, bool& sat) {
  for (int a = 0; a < 3; ++a) dst[a] = q16(p[a] - origin[a], kenka_net_kPositionUnit_m, sat);
}

Vec3 get_pos(const std::int16_t* src, const Vec3& origin) {
  return origin + Vec3(src[0], src[1], src[2]) * kenka_net_kPositionUnit_m;
}

}  // namespace

Vec3 quantisation_origin(const Vec3& size) {
  return Vec3(0.5 * size.x(), 0.5 * size.y(), 0.0);
}

std::vector<ChainRef> chain_order(const State& state) {
  std::vector<ChainRef> out;
  for (int i = 0; i < static_cast<int>(state.fliers.size()); ++i) {
    const FlierState& f = state.fliers[i];
    out.push_back({i, 0});
    if (f.line_cut && f.remnant.segments() > 0) out.push_back({i, 1});
    for (int t = 0; t < static_cast<int>(f.tails.size()); ++t) out.push_back({i, 2 + t});
  }
  return out;
}

void encode_snapshot(const std::string& match_id, const Vec3& origin, const State& state,
                     const std::vector<int>& input_age, const std::vector<bool>& connected, const Vec3& wind_m_s,
                     double clock_s, const SnapshotSettings& settings, std::size_t& cursor, SnapshotBuffers& out) {
  const int n = static_cast<int>(state.fliers.size());
  out.kites.assign(n, kenka_net_KiteSnap{});
  out.score.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    const FlierState& f = state.fliers[i];
    kenka_net_KiteSnap& k = out.kites[i];
    bool sat = false;
    const Vec2 body = i < static_cast<int>(state.players.size()) ? state.players[i].x : Vec2(f.hand.head<2>());
    k.body[0] = q16(body.x() - origin.x(), kenka_net_kPositionUnit_m, sat);
    k.body[1] = q16(body.y() - origin.y(), kenka_net_kPositionUnit_m, sat);
    put_pos(k.hand, f.hand, origin, sat);
    put_pos(k.kite, f.kite.x, origin, sat);
    for (int a = 0; a < 3; ++a) k.kite_v[a] = q16(f.kite.v[a], kenka_net_kVelocityUnit_m_s, sat);
    Quat q = f.kite.q.normalized();
    if (q.w() < 0.0) q.coeffs() *= -1.0;  // one of the two quaternions of an attitude
    const double c[4] = {q.w(), q.x(), q.y(), q.z()};
    for (int a = 0; a < 4; ++a)
      k.attitude[a] = static_cast<std::int16_t>(std::lround(std::clamp(c[a], -1.0, 1.0) * 32767.0));
    k.line_m = qu16(f.line.length_m(), kenka_net_kLineLengthUnit_m);
    k.tension = qu16(hand_tension_n(f), kenka_net_kTensionUnit_n);
    const bool down = i < static_cast<int>(state.progress.down.size()) && state.progress.down[i];
    const bool on = i < static_cast<int>(connected.size()) && connected[i];
    k.flags = static_cast<std::uint8_t>((f.line_cut ? 1 : 0) | (down ? 2 : 0) | (on ? 4 : 0) | (sat ? 8 : 0));
    const int age = i < static_cast<int>(input_age.size()) ? input_age[i] : -1;
    k.input_age = static_cast<std::uint8_t>(age < 0 ? 255 : std::min(age, 254));
    if (i < static_cast<int>(state.progress.score.size())) {
      out.score[i] =
          static_cast<std::int16_t>(std::clamp(std::lround(state.progress.score[i] * 10.0), -32767L, 32767L));
    }
  }
  const std::vector<ChainRef> order = chain_order(state);
  const int count = std::min<int>(settings.chains_per_snapshot, static_cast<int>(order.size()));
  out.chains.assign(count, kenka_net_ChainSnap{});
  out.points.resize(std::max<std::size_t>(out.points.size(), count));
  for (int c = 0; c < count; ++c) {
    const ChainRef ref = order[(cursor + c) % order.size()];
    const FlierState& f = state.fliers[ref.player];
    const ChainState& chain = ref.chain == 0 ? f.line : ref.chain == 1 ? f.remnant : f.tails[ref.chain - 2];
    const int nodes = static_cast<int>(chain.x.size());
    const int stride = std::max(1, (nodes - 1 + settings.max_points - 2) / std::max(1, settings.max_points - 1));
    std::vector<std::int16_t>& pts = out.points[c];
    pts.clear();
    bool sat = false;
    for (int j = 0; j < nodes; j += stride) {
      std::int16_t p[3];
      put_pos(p, chain.x[j], origin, sat);
      pts.insert(pts.end(), p, p + 3);
    }
    if ((nodes - 1) % stride != 0) {
      std::int16_t p[3];
      put_pos(p, chain.x[nodes - 1], origin, sat);
      pts.insert(pts.end(), p, p + 3);
    }
    kenka_net_ChainSnap& cs = out.chains[c];
    cs.player = static_cast<std::uint8_t>(ref.player);
    cs.chain = static_cast<std::uint8_t>(ref.chain);
    cs.nodes = static_cast<std::uint16_t>(nodes);
    cs.points._buffer = pts.data();
    cs.points._length = cs.points._maximum = static_cast<std::uint32_t>(pts.size());
    cs.points._release = false;
  }
  if (!order.empty()) cursor = (cursor + count) % order.size();

  kenka_net_Snapshot& s = out.sample;
  put(s.match_id, match_id);
  s.tick = state.tick;
  for (int a = 0; a < 3; ++a) s.wind_m_s[a] = static_cast<float>(wind_m_s[a]);
  s.clock_s = static_cast<float>(clock_s);
  s.score._buffer = out.score.data();
  s.score._length = s.score._maximum = static_cast<std::uint32_t>(out.score.size());
  s.score._release = false;
  s.kites._buffer = out.kites.data();
  s.kites._length = s.kites._maximum = static_cast<std::uint32_t>(out.kites.size());
  s.kites._release = false;
  s.chains._buffer = out.chains.data();
  s.chains._length = s.chains._maximum = static_cast<std::uint32_t>(out.chains.size());
  s.chains._release = false;
}

SnapshotView decode_snapshot(const kenka_net_Snapshot& s, const Vec3& origin, int players) {
  SnapshotView v;
  v.tick = s.tick;
  for (int a = 0; a < 3; ++a) v.wind_m_s[a] = s.wind_m_s[a];
  v.clock_s = s.clock_s;
  if (!v.wind_m_s.allFinite() || !std::isfinite(v.clock_s)) throw NetError("snapshot: wind or clock is not finite");
  if (static_cast<int>(s.kites._length) != players) {
    throw NetError("snapshot: " + std::to_string(s.kites._length) + " kites for a match of " + std::to_string(players) +
                   " players");
  }
  if (s.score._length != s.kites._length) throw NetError("snapshot: scores and kites differ in number");
  for (std::uint32_t i = 0; i < s.score._length; ++i) v.score.push_back(s.score._buffer[i] / 10.0);
  for (std::uint32_t i = 0; i < s.kites._length; ++i) {
    const kenka_net_KiteSnap& k = s.kites._buffer[i];
    KiteView kv;
    kv.body = origin.head<2>() + Vec2(k.body[0], k.body[1]) * kenka_net_kPositionUnit_m;
    kv.hand = get_pos(k.hand, origin);
    kv.kite = get_pos(k.kite, origin);
    kv.kite_v = Vec3(k.kite_v[0], k.kite_v[1], k.kite_v[2]) * kenka_net_kVelocityUnit_m_s;
    kv.attitude =
        Quat(k.attitude[0] / 32767.0, k.attitude[1] / 32767.0, k.attitude[2] / 32767.0, k.attitude[3] / 32767.0);
    if (std::abs(kv.attitude.norm() - 1.0) > 0.01) {
      throw NetError("snapshot: kite " + std::to_string(i) + "'s attitude is not a unit quaternion");
    }
    kv.attitude.normalize();
    kv.line_m = k.line_m * kenka_net_kLineLengthUnit_m;
    kv.tension_n = k.tension * kenka_net_kTensionUnit_n;
    kv.cut = k.flags & 1;
    kv.down = k.flags & 2;
    kv.connected = k.flags & 4;
    kv.saturated = k.flags & 8;
    kv.input_age = k.input_age == 255 ? -1 : k.input_age;
    v.kites.push_back(kv);
  }
  for (std::uint32_t c = 0; c < s.chains._length; ++c) {
    const kenka_net_ChainSnap& cs = s.chains._buffer[c];
    ChainView cv;
    cv.player = cs.player;
    cv.chain = cs.chain;
    cv.nodes = cs.nodes;
    if (cv.player >= players)
      throw NetError("snapshot: a chain of player " + std::to_string(cv.player) + ", who does not exist");
    if (cs.points._length % 3 != 0 || cs.points._length < 6) {
      throw NetError("snapshot: chain of player " + std::to_string(cv.player) + " has " +
                     std::to_string(cs.points._length) + " coordinates (at least two points, in threes)");
    }
    if (cs.points._length / 3 > cs.nodes) throw NetError("snapshot: a chain sends more points than it has nodes");
    for (std::uint32_t j = 0; j < cs.points._length; j += 3)
      cv.points.push_back(get_pos(cs.points._buffer + j, origin));
    v.chains.push_back(std::move(cv));
  }
  return v;
}

std::size_t snapshot_payload_bytes(const kenka_net_Snapshot& s) {
  // XCDR1 as Cyclone 0.10 writes it: 4-byte encapsulation header, then the fields at their
  // natural alignment.
  std::size_t b = 4;
  auto align = [&](std::size_t a) { b = (b + a - 1) / a * a; };
  const std::size_t id = std::char_traits<char>::length(s.match_id);
  b += 4 + id + 1;  // match_id (a string: length, chars, NUL)
  align(8);
  b += 8;       // tick
  b += 12 + 4;  // wind, clock
  b += 4 + 2 * s.score._length;
  align(4);
  b += 4 + s.kites._length * sizeof(kenka_net_KiteSnap);
  align(4);
  b += 4;
  for (std::uint32_t c = 0; c < s.chains._length; ++c) {
    b += 4;  // player, chain, nodes
    align(4);
    b += 4 + 2 * s.chains._buffer[c].points._length;
  }
  return b;
}

}  // namespace kenka::net
