#include "protocol/snapshot_codec.hpp"

#include <algorithm>
#include <cmath>

#include "protocol/dds_util.hpp"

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

const ChainState& chain_of(const State& state, const ChainRef& ref) {
  const FlierState& f = state.fliers[ref.player];
  return ref.chain == 0 ? f.line : ref.chain == 1 ? f.remnant : f.tails[ref.chain - 2];
}

namespace {

int stride_for(int nodes, int max_points) {
  return std::max(1, (nodes - 1 + max_points - 2) / std::max(1, max_points - 1));
}

int sent_points(int nodes, int max_points) {
  if (nodes < 2) return nodes;
  const int stride = stride_for(nodes, max_points);
  return (nodes - 1) / stride + 1 + ((nodes - 1) % stride != 0 ? 1 : 0);
}

// The reference point of sent point i of k: on the straight line between the (decoded) ends.
Vec3 on_chord(const Vec3& a, const Vec3& b, int i, int k) {
  return a + (b - a) * (static_cast<double>(i) / static_cast<double>(k - 1));
}

constexpr double kSqrt2 = 1.4142135623730951;

void put_attitude(kenka_net_KiteSnap& k, const Quat& attitude) {
  const Quat q = attitude.normalized();
  double c[4] = {q.w(), q.x(), q.y(), q.z()};
  int big = 0;
  for (int a = 1; a < 4; ++a)
    if (std::abs(c[a]) > std::abs(c[big])) big = a;
  if (c[big] < 0.0)
    for (double& v : c) v = -v;  // q and -q are one attitude: the one whose left-out part is >= 0
  for (int a = 0, j = 0; a < 4; ++a) {
    if (a == big) continue;
    k.attitude[j++] = static_cast<std::int16_t>(std::lround(std::clamp(c[a] * kSqrt2, -1.0, 1.0) * 32767.0));
  }
  k.flags = static_cast<std::uint8_t>((k.flags & 0x0f) | (big << 4));
}

}  // namespace

void encode_snapshot(const std::string& match_id, const Vec3& origin, const State& state,
                     const std::vector<int>& input_age, const std::vector<bool>& connected, const Vec3& wind_m_s,
                     double clock_s, const SnapshotPlan& plan, SnapshotBuffers& out, int max_points) {
  const int n = static_cast<int>(state.fliers.size());
  out.kites.assign(plan.kites.size(), kenka_net_KiteSnap{});
  out.score.clear();
  if (plan.score) {
    for (int i = 0; i < n; ++i) {
      const double pts = i < static_cast<int>(state.progress.score.size()) ? state.progress.score[i] : 0.0;
      out.score.push_back(static_cast<std::int16_t>(std::clamp(std::lround(pts * 10.0), -32767L, 32767L)));
    }
  }
  for (std::size_t slot = 0; slot < plan.kites.size(); ++slot) {
    const int i = plan.kites[slot];
    const FlierState& f = state.fliers[i];
    kenka_net_KiteSnap& k = out.kites[slot];
    bool sat = false;
    const Vec2 body = i < static_cast<int>(state.players.size()) ? state.players[i].x : Vec2(f.hand.head<2>());
    k.body[0] = q16(body.x() - origin.x(), kenka_net_kPositionUnit_m, sat);
    k.body[1] = q16(body.y() - origin.y(), kenka_net_kPositionUnit_m, sat);
    put_pos(k.hand, f.hand, origin, sat);
    put_pos(k.kite, f.kite.x, origin, sat);
    for (int a = 0; a < 3; ++a) k.kite_v[a] = q16(f.kite.v[a], kenka_net_kVelocityUnit_m_s, sat);
    k.line_m = qu16(f.line.length_m(), kenka_net_kLineLengthUnit_m);
    k.tension = qu16(hand_tension_n(f), kenka_net_kTensionUnit_n);
    const bool down = i < static_cast<int>(state.progress.down.size()) && state.progress.down[i];
    const bool on = i < static_cast<int>(connected.size()) && connected[i];
    k.player = static_cast<std::uint8_t>(i);
    k.flags = static_cast<std::uint8_t>((f.line_cut ? 1 : 0) | (down ? 2 : 0) | (on ? 4 : 0) | (sat ? 8 : 0));
    put_attitude(k, f.kite.q);
    const int age = i < static_cast<int>(input_age.size()) ? input_age[i] : -1;
    k.input_age = static_cast<std::uint8_t>(age < 0 ? 255 : std::min(age, 254));
  }
  const std::size_t count = plan.chains.size();
  out.chains.assign(count, kenka_net_ChainSnap{});
  out.bends.resize(std::max(out.bends.size(), count));
  std::vector<Vec3> sent;
  for (std::size_t c = 0; c < count; ++c) {
    const ChainRef ref = plan.chains[c];
    const ChainState& chain = chain_of(state, ref);
    const int nodes = static_cast<int>(chain.x.size());
    const int stride = stride_for(nodes, max_points);
    sent.clear();
    for (int j = 0; j < nodes; j += stride) sent.push_back(chain.x[j]);
    if ((nodes - 1) % stride != 0) sent.push_back(chain.x[nodes - 1]);
    if (sent.size() == 1) sent.push_back(sent.front());
    const int k = static_cast<int>(sent.size());
    kenka_net_ChainSnap& cs = out.chains[c];
    cs.player = static_cast<std::uint8_t>(ref.player);
    cs.chain = static_cast<std::uint8_t>(ref.chain);
    cs.nodes = static_cast<std::uint16_t>(std::max(nodes, 2));
    bool sat = false;
    put_pos(cs.ends, sent.front(), origin, sat);
    put_pos(cs.ends + 3, sent.back(), origin, sat);
    // The offsets from the chord the client will draw, so that its error is the offsets' only.
    const Vec3 a = get_pos(cs.ends, origin), b = get_pos(cs.ends + 3, origin);
    double biggest = 0.0;
    for (int i = 1; i + 1 < k; ++i) biggest = std::max(biggest, (sent[i] - on_chord(a, b, i, k)).cwiseAbs().maxCoeff());
    int scale = 0;
    while (scale < 15 && std::round(biggest / (kenka_net_kPositionUnit_m * std::ldexp(1.0, scale))) > 127.0) ++scale;
    const double unit = kenka_net_kPositionUnit_m * std::ldexp(1.0, scale);
    cs.scale = static_cast<std::uint8_t>(scale);
    std::vector<std::uint8_t>& bend = out.bends[c];
    bend.clear();
    for (int i = 1; i + 1 < k; ++i) {
      const Vec3 off = sent[i] - on_chord(a, b, i, k);
      for (int ax = 0; ax < 3; ++ax) {
        const double q = std::clamp(std::round(off[ax] / unit), -127.0, 127.0);
        bend.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(q)));
      }
    }
    cs.bend._buffer = bend.data();
    cs.bend._length = cs.bend._maximum = static_cast<std::uint32_t>(bend.size());
    cs.bend._release = false;
  }

  kenka_net_Snapshot& s = out.sample;
  put(s.match_id, match_id);
  s.tick = state.tick;
  bool wind_sat = false;  // a wind past 1638 m/s saturates: nothing to flag
  for (int a = 0; a < 3; ++a) s.wind[a] = q16(wind_m_s[a], kenka_net_kVelocityUnit_m_s, wind_sat);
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
  // Sealed after encoding (wire_auth.hpp), in `out.auth`.
  s.auth._buffer = nullptr;
  s.auth._length = s.auth._maximum = 0;
  s.auth._release = false;
}

const KiteView* SnapshotView::kite_of(int player) const {
  for (const KiteView& k : kites)
    if (k.player == player) return &k;
  return nullptr;
}

SnapshotView decode_snapshot(const kenka_net_Snapshot& s, const Vec3& origin, int players) {
  SnapshotView v;
  v.tick = s.tick;
  for (int a = 0; a < 3; ++a) v.wind_m_s[a] = s.wind[a] * kenka_net_kVelocityUnit_m_s;
  v.clock_s = s.clock_s;
  if (!std::isfinite(v.clock_s)) throw NetError("snapshot: the clock is not finite");
  if (s.score._length != 0 && static_cast<int>(s.score._length) != players) {
    throw NetError("snapshot: " + std::to_string(s.score._length) + " scores for a match of " +
                   std::to_string(players) + " players");
  }
  for (std::uint32_t i = 0; i < s.score._length; ++i) v.score.push_back(s.score._buffer[i] / 10.0);
  int last_player = -1;
  for (std::uint32_t i = 0; i < s.kites._length; ++i) {
    const kenka_net_KiteSnap& k = s.kites._buffer[i];
    KiteView kv;
    kv.player = k.player;
    if (kv.player >= players) {
      throw NetError("snapshot: a kite of player " + std::to_string(kv.player) + " in a match of " +
                     std::to_string(players) + " players");
    }
    if (kv.player <= last_player)
      throw NetError("snapshot: kites out of order (player " + std::to_string(kv.player) + ")");
    last_player = kv.player;
    kv.body = origin.head<2>() + Vec2(k.body[0], k.body[1]) * kenka_net_kPositionUnit_m;
    kv.hand = get_pos(k.hand, origin);
    kv.kite = get_pos(k.kite, origin);
    kv.kite_v = Vec3(k.kite_v[0], k.kite_v[1], k.kite_v[2]) * kenka_net_kVelocityUnit_m_s;
    const int big = (k.flags >> 4) & 3;
    double c[4], sum = 0.0;
    for (int a = 0, j = 0; a < 4; ++a) {
      if (a == big) continue;
      c[a] = k.attitude[j++] / (32767.0 * kSqrt2);
      sum += c[a] * c[a];
    }
    if (sum > 1.0 + 1e-3) {
      throw NetError("snapshot: kite " + std::to_string(kv.player) + "'s attitude is not a unit quaternion");
    }
    c[big] = std::sqrt(std::max(0.0, 1.0 - sum));
    kv.attitude = Quat(c[0], c[1], c[2], c[3]).normalized();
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
    if (cs.bend._length % 3 != 0) {
      throw NetError("snapshot: chain of player " + std::to_string(cv.player) + " has " +
                     std::to_string(cs.bend._length) + " offsets (x, y, z: in threes)");
    }
    const std::uint32_t k = cs.bend._length / 3 + 2;
    if (k > cs.nodes) throw NetError("snapshot: a chain sends more points than it has nodes");
    if (cs.scale > 15) throw NetError("snapshot: a chain's scale " + std::to_string(cs.scale) + " is beyond 15");
    const double unit = kenka_net_kPositionUnit_m * std::ldexp(1.0, cs.scale);
    const Vec3 a = get_pos(cs.ends, origin), b = get_pos(cs.ends + 3, origin);
    cv.points.push_back(a);
    for (std::uint32_t i = 1; i + 1 < k; ++i) {
      const std::uint8_t* o = cs.bend._buffer + 3 * (i - 1);
      const Vec3 off(static_cast<std::int8_t>(o[0]), static_cast<std::int8_t>(o[1]), static_cast<std::int8_t>(o[2]));
      cv.points.push_back(on_chord(a, b, static_cast<int>(i), static_cast<int>(k)) + off * unit);
    }
    cv.points.push_back(b);
    v.chains.push_back(std::move(cv));
  }
  return v;
}

namespace {

// XCDR1 as Cyclone 0.10 writes it: a 4-byte encapsulation header, then the fields aligned to
// their size counted from the end of that header, padded to a multiple of 4.
struct CdrCount {
  std::size_t b = 0;
  void align(std::size_t a) { b = (b + a - 1) / a * a; }
  void add(std::size_t bytes, std::size_t a) {
    align(a);
    b += bytes;
  }
};

}  // namespace

std::size_t snapshot_payload_bytes(const kenka_net_Snapshot& s) {
  CdrCount c;
  c.add(4 + std::char_traits<char>::length(s.match_id) + 1, 4);  // match_id: length, chars, NUL
  c.add(8, 8);                                                   // tick
  c.add(8, 2);                                                   // wind, sent_us
  c.add(4, 4);                                                   // clock
  c.add(4, 4);
  c.add(2 * s.score._length, 2);
  c.add(4, 4);
  for (std::uint32_t i = 0; i < s.kites._length; ++i) {
    c.add(32, 2);  // body, hand, kite, kite_v, attitude, line_m, tension
    c.add(3, 1);   // player, flags, input_age
  }
  c.add(4, 4);
  for (std::uint32_t i = 0; i < s.chains._length; ++i) {
    c.add(2, 1);   // player, chain
    c.add(14, 2);  // nodes, ends
    c.add(1, 1);   // scale
    c.add(4, 4);
    c.add(s.chains._buffer[i].bend._length, 1);
  }
  c.add(4, 4);  // auth
  c.add(s.auth._length, 1);
  c.align(4);  // the payload is padded to whole 4 bytes (the header says by how much)
  return 4 + c.b;
}

std::size_t haptic_feed_bytes() {
  CdrCount c;
  c.add(2, 2);                          // player
  c.add(8, 8);                          // tick
  c.add(20, 4);                         // tension, stiffness, direction
  c.add(8, 8);                          // input_tick
  c.add(kenka_net_kStreamMacBytes, 1);  // mac
  c.align(4);
  return 4 + c.b;
}

std::size_t snapshot_head_bytes(std::size_t match_id_chars, std::size_t score, std::size_t auth_bytes) {
  CdrCount c;  // exactly as snapshot_payload_bytes counts it, up to the kites
  c.add(4 + match_id_chars + 1, 4);
  c.add(8, 8);
  c.add(8, 2);
  c.add(4, 4);
  c.add(4, 4);
  c.add(2 * score, 2);
  c.add(4, 4);
  // Then at most: the pad before the chains' count, it, the pad before the auth's count, it,
  // the auth, the last pad.
  return 4 + c.b + 3 + 4 + 3 + 4 + auth_bytes + 3;
}

std::size_t chain_snap_bytes(int nodes, int max_points) {
  return 25 + 3 * static_cast<std::size_t>(std::max(0, sent_points(std::max(nodes, 2), max_points) - 2));
}

}  // namespace kenka::net
