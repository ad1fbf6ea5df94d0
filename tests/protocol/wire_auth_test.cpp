// The canonical bytes that signatures and MACs cover (issue #33, protocol/wire_auth.hpp): fixed
// by a worked example that docs/protocol.md gives too (another implementation can check itself
// against it), different for every field of a sample and for every topic, and sealed samples
// that verify until anything in them changes.
#include "protocol/wire_auth.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <vector>

#include "protocol/dds_util.hpp"

namespace kenka::net {
namespace {

TEST(WireAuth, AnInputsCanonicalBytesAreTheWorkedExample) {
  kenka_net_InputFrame f{};
  f.tick = 258;             // 0x0102
  f.workspace_m[0] = 1.0f;  // 0x3f800000
  f.reel_rate_m_s = -2.0f;  // 0xc0000000
  f.buttons = 5;
  kenka_net_PlayerInput s{};
  put(s.match_id, "m1");
  s.player = 3;
  s.serial = 7;
  s.frames._buffer = &f;
  s.frames._length = s.frames._maximum = 1;
  Bytes b;
  canon(s, b);
  // "kenka/6/input" with its length, the match id with its length, player (int16), serial
  // (uint64), the frames' count, then each frame: tick, workspace x y z, reel, walk x y,
  // buttons; all little-endian.
  const std::string expected =
      "0d000000"
      "6b656e6b612f362f696e707574"  // tag
      "02000000"
      "6d31"              // match id
      "0300"              // player
      "0700000000000000"  // serial
      "01000000"          // frames
      "0201000000000000"  // tick
      "0000803f"
      "00000000"
      "00000000"  // workspace_m
      "000000c0"  // reel_rate_m_s
      "00000000"
      "00000000"   // walk_m_s
      "05000000";  // buttons
  EXPECT_EQ(to_hex(b.data(), b.size()), expected);
}

TEST(WireAuth, EveryFieldOfAnAnnouncementIsSigned) {
  const SigningKey host = SigningKey::generate();
  std::vector<kenka_net_SlotInfo> slots(2);
  put(slots[0].name, "alice");
  put(slots[1].kite, "rectangle");
  char config[] = "config text";
  kenka_net_Announcement a{};
  put(a.match_id, "meadow-1a2b");
  a.protocol = kenka_net_kProtocolVersion;
  a.incarnation = 99;
  put(a.arena, "meadow");
  a.phase = kenka_net_RUNNING;
  a.slots = 2;
  a.free_slots = 1;
  a.tick_hz = 120;
  a.snapshot_hz = 60;
  a.tick = 1000;
  a.match_s = 180;
  a.config = config;
  a.players._buffer = slots.data();
  a.players._length = a.players._maximum = 2;
  put_key(a.host_sign_key, host.public_key);
  Bytes scratch;
  seal(a, host, scratch);
  ASSERT_TRUE(authentic(a, host.public_key, scratch));
  // Each change: the signature no longer verifies.
  const std::vector<std::function<void(kenka_net_Announcement&)>> changes = {
      [](auto& x) { x.match_id[0] = 'M'; },
      [](auto& x) { ++x.protocol; },
      [](auto& x) { ++x.incarnation; },
      [](auto& x) { x.arena[0] = 'x'; },
      [](auto& x) { x.phase = kenka_net_OVER; },
      [](auto& x) { ++x.slots; },
      [](auto& x) { --x.free_slots; },
      [](auto& x) { ++x.tick_hz; },
      [](auto& x) { ++x.snapshot_hz; },
      [](auto& x) { ++x.tick; },
      [](auto& x) { x.match_s = 60; },
      [](auto& x) { x.config[0] = 'C'; },
      [](auto& x) { x.players._buffer[0].name[0] = 'A'; },
      [](auto& x) { x.players._buffer[1].bot = true; },
      [](auto& x) { x.players._buffer[1].connected = true; },
      [](auto& x) { x.players._buffer[1].team = 1; },
      [](auto& x) { x.players._buffer[1].kite[0] = 'R'; },
      [](auto& x) { x.players._length = 1; },
      [](auto& x) { x.host_sign_key[0] ^= 1; },
      [](auto& x) { x.host_kx_key[0] ^= 1; },
      [](auto& x) { x.signature[10] ^= 1; },
  };
  for (std::size_t i = 0; i < changes.size(); ++i) {
    kenka_net_Announcement b = a;
    std::vector<kenka_net_SlotInfo> slots_b = slots;
    char config_b[sizeof config];
    std::memcpy(config_b, config, sizeof config);
    b.players._buffer = slots_b.data();
    b.config = config_b;
    changes[i](b);
    EXPECT_FALSE(authentic(b, host.public_key, scratch)) << "change " << i;
  }
  // Signed by another key: not the host's.
  EXPECT_FALSE(authentic(a, SigningKey::generate().public_key, scratch));
}

TEST(WireAuth, ASignatureOverOneTopicNeverPassesForAnother) {
  // An event and a join reply laid out alike would still differ in their tags.
  Bytes a, b;
  kenka_net_MatchEvent e{};
  kenka_net_JoinReply r{};
  canon(e, a);
  canon(r, b);
  ASSERT_GE(a.size(), 17u);
  EXPECT_NE(Bytes(a.begin(), a.begin() + 17), Bytes(b.begin(), b.begin() + 17));
}

TEST(WireAuth, SealedSamplesVerifyUntilTheyChange) {
  const SigningKey host = SigningKey::generate(), client = SigningKey::generate();
  SessionKey key;
  key.fill(3);
  Bytes scratch;
  kenka_net_MatchEvent e{};
  put(e.match_id, "m");
  e.seq = 4;
  e.kind = kenka_net_CUT;
  put(e.text, "cut bob's line by alice");
  seal(e, host, scratch);
  EXPECT_TRUE(authentic(e, host.public_key, scratch));
  e.other = 2;
  EXPECT_FALSE(authentic(e, host.public_key, scratch));

  kenka_net_JoinRequest q{};
  put(q.match_id, "m");
  q.nonce = 11;
  put_key(q.client_sign_key, client.public_key);
  seal(q, client, scratch);
  EXPECT_TRUE(authentic(q, client.public_key, scratch));
  q.rejoin_player = 2;  // another slot than the one signed for
  EXPECT_FALSE(authentic(q, client.public_key, scratch));

  kenka_net_JoinReply r{};
  put(r.match_id, "m");
  r.answer = kenka_net_JOIN_REFUSED;
  seal(r, host, scratch);
  EXPECT_TRUE(authentic(r, host.public_key, scratch));
  r.answer = kenka_net_JOIN_ACCEPTED;
  EXPECT_FALSE(authentic(r, host.public_key, scratch));

  kenka_net_HapticFeed h{};
  h.player = 1;
  h.tension_n = 12.5f;
  seal(h, "m", key, scratch);
  EXPECT_TRUE(authentic(h, "m", key, scratch));
  EXPECT_FALSE(authentic(h, "n", key, scratch));  // the same feed in another match
  h.tension_n = 500.0f;
  EXPECT_FALSE(authentic(h, "m", key, scratch));

  kenka_net_Snapshot s{};
  put(s.match_id, "m");
  s.tick = 77;
  Bytes auth;
  seal_mac(s, key, scratch, auth);
  EXPECT_EQ(s.auth._length, kenka_net_kStreamMacBytes);
  EXPECT_TRUE(authentic_mac(s, key, scratch));
  EXPECT_FALSE(authentic_signature(s, host.public_key, scratch));  // a MAC is not a signature
  seal_signature(s, host, scratch, auth);
  EXPECT_EQ(s.auth._length, kenka_net_kSignatureBytes);
  EXPECT_TRUE(authentic_signature(s, host.public_key, scratch));
  EXPECT_FALSE(authentic_mac(s, key, scratch));
  ++s.tick;
  EXPECT_FALSE(authentic_signature(s, host.public_key, scratch));
}

}  // namespace
}  // namespace kenka::net
