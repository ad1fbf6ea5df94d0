#include "protocol/wire_auth.hpp"

#include <cstring>

namespace kenka::net {

namespace {

class Canon {
 public:
  Canon(Bytes& out, const char* tag) : b_(out) {
    b_.clear();
    str(tag, std::strlen(tag));
  }
  template <typename T>
  void le(T v) {
    std::uint64_t u = 0;
    if constexpr (sizeof(T) == 8) {
      std::memcpy(&u, &v, 8);
    } else if constexpr (sizeof(T) == 4) {
      std::uint32_t w;
      std::memcpy(&w, &v, 4);
      u = w;
    } else if constexpr (sizeof(T) == 2) {
      std::uint16_t w;
      std::memcpy(&w, &v, 2);
      u = w;
    } else {
      std::uint8_t w;
      std::memcpy(&w, &v, 1);
      u = w;
    }
    for (std::size_t i = 0; i < sizeof(T); ++i) b_.push_back(static_cast<std::uint8_t>(u >> (8 * i)));
  }
  void u32(std::uint32_t v) { le(v); }
  void str(const char* s, std::size_t n) {
    u32(static_cast<std::uint32_t>(n));
    b_.insert(b_.end(), s, s + n);
  }
  // A bounded IDL string (char[N + 1]): up to its NUL or its bound.
  template <std::size_t N>
  void text(const char (&s)[N]) {
    str(s, strnlen(s, N));
  }
  void text(const char* s) { s ? str(s, std::strlen(s)) : str("", 0); }
  void raw(const std::uint8_t* p, std::size_t n) { b_.insert(b_.end(), p, p + n); }
  template <std::size_t N>
  void raw(const std::uint8_t (&p)[N]) {
    raw(p, N);
  }
  template <typename T, std::size_t N>
  void each(const T (&a)[N]) {
    for (const T& v : a) le(v);
  }

 private:
  Bytes& b_;
};

}  // namespace

void canon(const kenka_net_Announcement& s, Bytes& out) {
  Canon c(out, "kenka/6/announcement");
  c.text(s.match_id);
  c.u32(s.protocol);
  c.le(s.incarnation);
  c.text(s.arena);
  c.u32(static_cast<std::uint32_t>(s.phase));
  c.le(s.slots);
  c.le(s.free_slots);
  c.le(s.tick_hz);
  c.le(s.snapshot_hz);
  c.le(s.tick);
  c.le(s.match_s);
  c.text(s.label);
  c.le(s.start_in_s);
  c.text(s.config);
  c.u32(s.players._length);
  for (std::uint32_t i = 0; i < s.players._length; ++i) {
    const kenka_net_SlotInfo& p = s.players._buffer[i];
    c.text(p.name);
    c.le(static_cast<std::uint8_t>(p.bot));
    c.le(static_cast<std::uint8_t>(p.connected));
    c.le(p.team);
    c.text(p.kite);
  }
  c.raw(s.host_sign_key);
  c.raw(s.host_kx_key);
}

void canon(const kenka_net_JoinRequest& s, Bytes& out) {
  Canon c(out, "kenka/6/join_request");
  c.text(s.match_id);
  c.le(s.nonce);
  c.u32(s.protocol);
  c.text(s.name);
  c.text(s.client_kind);
  c.le(s.incarnation);
  c.raw(s.client_sign_key);
  c.raw(s.client_kx_key);
  c.le(s.rejoin_player);
  c.raw(s.challenge);
  c.le(s.kite_offer);
}

void canon(const kenka_net_KiteOffer& s, Bytes& out) {
  Canon c(out, "kenka/6/kite_offer");
  c.text(s.match_id);
  c.raw(s.client_sign_key);
  c.le(s.serial);
  c.text(s.kite);
  c.text(s.design);
  c.u32(s.picture._length);
  if (s.picture._length) c.raw(s.picture._buffer, s.picture._length);
}

void canon(const kenka_net_KiteTexture& s, Bytes& out) {
  Canon c(out, "kenka/6/kite_texture");
  c.text(s.match_id);
  c.text(s.kite);
  c.u32(s.picture._length);
  if (s.picture._length) c.raw(s.picture._buffer, s.picture._length);
}

void canon(const kenka_net_JoinReply& s, Bytes& out) {
  Canon c(out, "kenka/6/join_reply");
  c.text(s.match_id);
  c.le(s.nonce);
  c.u32(static_cast<std::uint32_t>(s.answer));
  c.text(s.reason);
  c.le(s.player);
  c.le(s.incarnation);
  c.raw(s.client_kx_key);
  c.raw(s.challenge);
  c.u32(s.event_seq);
}

void canon(const kenka_net_PlayerInput& s, Bytes& out) {
  Canon c(out, "kenka/6/input");
  c.text(s.match_id);
  c.le(s.player);
  c.le(s.serial);
  c.u32(s.frames._length);
  for (std::uint32_t i = 0; i < s.frames._length; ++i) {
    const kenka_net_InputFrame& f = s.frames._buffer[i];
    c.le(f.tick);
    c.each(f.workspace_m);
    c.le(f.reel_rate_m_s);
    c.each(f.walk_m_s);
    c.u32(f.buttons);
  }
}

void canon(const kenka_net_Snapshot& s, Bytes& out) {
  Canon c(out, "kenka/6/snapshot");
  c.text(s.match_id);
  c.le(s.tick);
  c.each(s.wind);
  c.le(s.sent_us);
  c.le(s.clock_s);
  c.u32(s.score._length);
  for (std::uint32_t i = 0; i < s.score._length; ++i) c.le(s.score._buffer[i]);
  c.u32(s.kites._length);
  for (std::uint32_t i = 0; i < s.kites._length; ++i) {
    const kenka_net_KiteSnap& k = s.kites._buffer[i];
    c.each(k.body);
    c.each(k.hand);
    c.each(k.kite);
    c.each(k.kite_v);
    c.each(k.attitude);
    c.le(k.line_m);
    c.le(k.tension);
    c.le(k.player);
    c.le(k.flags);
    c.le(k.input_age);
  }
  c.u32(s.chains._length);
  for (std::uint32_t i = 0; i < s.chains._length; ++i) {
    const kenka_net_ChainSnap& ch = s.chains._buffer[i];
    c.le(ch.player);
    c.le(ch.chain);
    c.le(ch.nodes);
    c.each(ch.ends);
    c.le(ch.scale);
    c.u32(ch.bend._length);
    if (ch.bend._length) c.raw(ch.bend._buffer, ch.bend._length);
  }
}

void canon(const kenka_net_MatchEvent& s, Bytes& out) {
  Canon c(out, "kenka/6/event");
  c.text(s.match_id);
  c.u32(s.seq);
  c.le(s.tick);
  c.u32(static_cast<std::uint32_t>(s.kind));
  c.le(s.player);
  c.le(s.other);
  c.le(s.height_m);
  c.text(s.text);
}

void canon(const kenka_net_HapticFeed& s, const std::string& match_id, Bytes& out) {
  Canon c(out, "kenka/6/haptic");
  c.str(match_id.data(), match_id.size());
  c.le(s.player);
  c.le(s.tick);
  c.le(s.tension_n);
  c.le(s.stiffness_n_m);
  c.each(s.direction);
  c.le(s.input_tick);
}

namespace {

template <typename T, std::size_t N>
void sign_into(T& s, std::uint8_t (&field)[N], const SigningKey& key, Bytes& scratch) {
  static_assert(N == 64);
  canon(s, scratch);
  const Signature sig = sign(key, scratch);
  std::memcpy(field, sig.data(), N);
}

template <typename T, std::size_t N>
void mac_into(T& s, std::uint8_t (&field)[N], const SessionKey& key, Bytes& scratch) {
  static_assert(N == 16);
  canon(s, scratch);
  const Mac m = mac(key, scratch);
  std::memcpy(field, m.data(), N);
}

}  // namespace

void seal(kenka_net_Announcement& s, const SigningKey& host, Bytes& scratch) {
  sign_into(s, s.signature, host, scratch);
}
void seal(kenka_net_JoinRequest& s, const SigningKey& client, Bytes& scratch) {
  sign_into(s, s.proof, client, scratch);
}
void seal(kenka_net_JoinReply& s, const SigningKey& host, Bytes& scratch) {
  sign_into(s, s.signature, host, scratch);
}
void seal(kenka_net_MatchEvent& s, const SigningKey& host, Bytes& scratch) {
  sign_into(s, s.signature, host, scratch);
}
void seal(kenka_net_KiteOffer& s, const SigningKey& client, Bytes& scratch) {
  sign_into(s, s.proof, client, scratch);
}
void seal(kenka_net_KiteTexture& s, const SigningKey& host, Bytes& scratch) {
  sign_into(s, s.signature, host, scratch);
}
bool authentic(const kenka_net_KiteOffer& s, Bytes& scratch) {
  canon(s, scratch);
  return verify(key_of(s.client_sign_key), scratch, s.proof);
}
bool authentic(const kenka_net_KiteTexture& s, const PublicKey& host, Bytes& scratch) {
  canon(s, scratch);
  return verify(host, scratch, s.signature);
}
bool authentic(const kenka_net_Announcement& s, const PublicKey& host, Bytes& scratch) {
  canon(s, scratch);
  return verify(host, scratch, s.signature);
}
bool authentic(const kenka_net_JoinRequest& s, const PublicKey& client, Bytes& scratch) {
  canon(s, scratch);
  return verify(client, scratch, s.proof);
}
bool authentic(const kenka_net_JoinReply& s, const PublicKey& host, Bytes& scratch) {
  canon(s, scratch);
  return verify(host, scratch, s.signature);
}
bool authentic(const kenka_net_MatchEvent& s, const PublicKey& host, Bytes& scratch) {
  canon(s, scratch);
  return verify(host, scratch, s.signature);
}

void seal(kenka_net_PlayerInput& s, const SessionKey& key, Bytes& scratch) {
  mac_into(s, s.mac, key, scratch);
}
void seal(kenka_net_HapticFeed& s, const std::string& match_id, const SessionKey& key, Bytes& scratch) {
  canon(s, match_id, scratch);
  const Mac m = mac(key, scratch);
  static_assert(sizeof s.mac == kenka_net_kStreamMacBytes);
  std::memcpy(s.mac, m.data(), sizeof s.mac);
}
bool authentic(const kenka_net_PlayerInput& s, const SessionKey& key, Bytes& scratch) {
  canon(s, scratch);
  return verify_mac(key, scratch, s.mac);
}
bool authentic(const kenka_net_HapticFeed& s, const std::string& match_id, const SessionKey& key, Bytes& scratch) {
  canon(s, match_id, scratch);
  return verify_mac(key, scratch, s.mac, sizeof s.mac);
}

namespace {
void point_auth(kenka_net_Snapshot& s, Bytes& storage) {
  s.auth._buffer = storage.data();
  s.auth._length = s.auth._maximum = static_cast<std::uint32_t>(storage.size());
  s.auth._release = false;
}
}  // namespace

void seal_mac(kenka_net_Snapshot& s, const SessionKey& key, Bytes& scratch, Bytes& auth_storage) {
  canon(s, scratch);
  const Mac m = mac(key, scratch);
  auth_storage.assign(m.begin(), m.begin() + kenka_net_kStreamMacBytes);
  point_auth(s, auth_storage);
}

void seal_signature(kenka_net_Snapshot& s, const SigningKey& host, Bytes& scratch, Bytes& auth_storage) {
  canon(s, scratch);
  const Signature sig = sign(host, scratch);
  auth_storage.assign(sig.begin(), sig.end());
  point_auth(s, auth_storage);
}

bool authentic_mac(const kenka_net_Snapshot& s, const SessionKey& key, Bytes& scratch) {
  if (s.auth._length != kenka_net_kStreamMacBytes || !s.auth._buffer) return false;
  canon(s, scratch);
  return verify_mac(key, scratch, s.auth._buffer, kenka_net_kStreamMacBytes);
}

bool authentic_signature(const kenka_net_Snapshot& s, const PublicKey& host, Bytes& scratch) {
  if (s.auth._length != kenka_net_kSignatureBytes || !s.auth._buffer) return false;
  canon(s, scratch);
  return verify(host, scratch, s.auth._buffer);
}

PublicKey key_of(const std::uint8_t (&field)[32]) {
  PublicKey k;
  std::memcpy(k.data(), field, 32);
  return k;
}

void put_key(std::uint8_t (&field)[32], const PublicKey& key) {
  std::memcpy(field, key.data(), 32);
}

}  // namespace kenka::net
