// A kenka_net_Snapshot made from the fuzz bytes, field by field in IDL order (snapshot_fuzz.cpp),
// and the same bytes written from a real snapshot (the seed tool). It holds what Cyclone DDS
// guarantees of a sample it delivers, and only that: the match id is NUL-terminated within its
// 32 characters, and no sequence is longer than its IDL bound (score 16, kites 16, chains 48,
// auth 64; a chain's bend is unbounded, here up to 65535 bytes). Everything else is as the
// bytes say.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "protocol/kenka.h"
#include "tests/fuzz/fuzz_support.hpp"

namespace kenka::fuzz {

struct OwnedSnapshot {
  std::vector<std::int16_t> score;
  std::vector<kenka_net_KiteSnap> kites;
  std::vector<kenka_net_ChainSnap> chains;
  std::vector<std::vector<std::uint8_t>> bends;
  std::vector<std::uint8_t> auth;
  kenka_net_Snapshot s{};

  // The sample's sequences point into the vectors (after the last resize).
  void point() {
    s.score = {static_cast<std::uint32_t>(score.size()), static_cast<std::uint32_t>(score.size()),
               score.empty() ? nullptr : score.data(), false};
    s.kites = {static_cast<std::uint32_t>(kites.size()), static_cast<std::uint32_t>(kites.size()),
               kites.empty() ? nullptr : kites.data(), false};
    for (std::size_t i = 0; i < chains.size(); ++i) {
      auto& b = bends[i];
      chains[i].bend = {static_cast<std::uint32_t>(b.size()), static_cast<std::uint32_t>(b.size()),
                        b.empty() ? nullptr : b.data(), false};
    }
    s.chains = {static_cast<std::uint32_t>(chains.size()), static_cast<std::uint32_t>(chains.size()),
                chains.empty() ? nullptr : chains.data(), false};
    s.auth = {static_cast<std::uint32_t>(auth.size()), static_cast<std::uint32_t>(auth.size()),
              auth.empty() ? nullptr : auth.data(), false};
  }
};

inline void read_kite(Reader& r, kenka_net_KiteSnap& k) {
  for (auto& v : k.body) v = r.take<std::int16_t>();
  for (auto& v : k.hand) v = r.take<std::int16_t>();
  for (auto& v : k.kite) v = r.take<std::int16_t>();
  for (auto& v : k.kite_v) v = r.take<std::int16_t>();
  for (auto& v : k.attitude) v = r.take<std::int16_t>();
  k.line_m = r.take<std::uint16_t>();
  k.tension = r.take<std::uint16_t>();
  k.player = r.take<std::uint8_t>();
  k.flags = r.take<std::uint8_t>();
  k.input_age = r.take<std::uint8_t>();
}

// The layout: u8 match id length (mod 33) and its chars; u64 tick; i16 x3 wind; u16 sent_us;
// f32 clock (its bits, NaN included); u8 score count (mod 17), i16 each; u8 kites (mod 17),
// each its fields in IDL order; u8 chains (mod 49), each player, chain, u16 nodes, i16 x6 ends,
// u8 scale, u16 bend bytes and the bytes; u8 auth bytes (mod 65) and the bytes.
inline void read_snapshot(Reader& r, OwnedSnapshot& o) {
  kenka_net_Snapshot& s = o.s;
  const std::size_t id = r.take<std::uint8_t>() % 33;
  r.bytes(s.match_id, id);
  s.match_id[id] = '\0';
  s.tick = r.take<std::uint64_t>();
  for (auto& w : s.wind) w = r.take<std::int16_t>();
  s.sent_us = r.take<std::uint16_t>();
  s.clock_s = r.take<float>();
  o.score.resize(r.take<std::uint8_t>() % 17);
  for (auto& v : o.score) v = r.take<std::int16_t>();
  o.kites.resize(r.take<std::uint8_t>() % 17);
  for (auto& k : o.kites) read_kite(r, k);
  const std::size_t chains = r.take<std::uint8_t>() % 49;
  o.chains.assign(chains, kenka_net_ChainSnap{});
  o.bends.assign(chains, {});
  for (std::size_t i = 0; i < chains; ++i) {
    kenka_net_ChainSnap& c = o.chains[i];
    c.player = r.take<std::uint8_t>();
    c.chain = r.take<std::uint8_t>();
    c.nodes = r.take<std::uint16_t>();
    for (auto& e : c.ends) e = r.take<std::int16_t>();
    c.scale = r.take<std::uint8_t>();
    o.bends[i].resize(std::min<std::size_t>(r.take<std::uint16_t>(), r.left()));
    r.bytes(o.bends[i].data(), o.bends[i].size());
  }
  o.auth.resize(std::min<std::size_t>(r.take<std::uint8_t>() % 65, r.left()));
  r.bytes(o.auth.data(), o.auth.size());
  o.point();
}

inline void write_snapshot(Writer& w, const kenka_net_Snapshot& s) {
  const std::size_t id = strnlen(s.match_id, 32);
  w.put(static_cast<std::uint8_t>(id));
  w.bytes(s.match_id, id);
  w.put(s.tick);
  for (auto v : s.wind) w.put(v);
  w.put(s.sent_us);
  w.put(s.clock_s);
  w.put(static_cast<std::uint8_t>(s.score._length));
  for (std::uint32_t i = 0; i < s.score._length; ++i) w.put(s.score._buffer[i]);
  w.put(static_cast<std::uint8_t>(s.kites._length));
  for (std::uint32_t i = 0; i < s.kites._length; ++i) {
    const kenka_net_KiteSnap& k = s.kites._buffer[i];
    for (auto v : k.body) w.put(v);
    for (auto v : k.hand) w.put(v);
    for (auto v : k.kite) w.put(v);
    for (auto v : k.kite_v) w.put(v);
    for (auto v : k.attitude) w.put(v);
    w.put(k.line_m);
    w.put(k.tension);
    w.put(k.player);
    w.put(k.flags);
    w.put(k.input_age);
  }
  w.put(static_cast<std::uint8_t>(s.chains._length));
  for (std::uint32_t i = 0; i < s.chains._length; ++i) {
    const kenka_net_ChainSnap& c = s.chains._buffer[i];
    w.put(c.player);
    w.put(c.chain);
    w.put(c.nodes);
    for (auto v : c.ends) w.put(v);
    w.put(c.scale);
    w.put(static_cast<std::uint16_t>(c.bend._length));
    w.bytes(c.bend._buffer, c.bend._length);
  }
  w.put(static_cast<std::uint8_t>(s.auth._length));
  w.bytes(s.auth._buffer, s.auth._length);
}

}  // namespace kenka::fuzz
