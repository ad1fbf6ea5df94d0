// The keys of kenka's trust model (issue #33, docs/protocol.md "Trust"), over libsodium:
// Ed25519 signing keys (the host's per match, a client's identity), X25519 key agreement
// (crypto_kx) for the session keys, and keyed BLAKE2b MACs of 16 bytes under them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace kenka::net {

using PublicKey = std::array<std::uint8_t, 32>;
using Signature = std::array<std::uint8_t, 64>;
using Mac = std::array<std::uint8_t, 16>;
using SessionKey = std::array<std::uint8_t, 32>;
using Bytes = std::vector<std::uint8_t>;

// An Ed25519 key pair: the host's for a match, or a client's identity (what a rejoin proves).
struct SigningKey {
  PublicKey public_key{};
  std::array<std::uint8_t, 64> secret{};  // libsodium's form: the seed, then the public key
  static SigningKey generate();
  // From the 64-byte secret; false where it is not one (its public half does not match its seed).
  static bool from_secret(const std::uint8_t* secret64, SigningKey& out);
  ~SigningKey();
};

// An X25519 key pair for one session's key agreement.
struct KxKey {
  PublicKey public_key{};
  std::array<std::uint8_t, 32> secret{};
  static KxKey generate();
  ~KxKey();
};

// The two keys of a session: `rx` for what this end receives, `tx` for what it sends. The
// client's tx is the host's rx and the other way round.
struct Session {
  SessionKey rx{}, tx{};
  bool valid = false;
};
// False `valid` where the other end's key is not a usable X25519 key (a low-order point).
Session client_session(const KxKey& client, const PublicKey& host_kx);
Session host_session(const KxKey& host, const PublicKey& client_kx);

Signature sign(const SigningKey& key, const Bytes& message);
bool verify(const PublicKey& key, const Bytes& message, const std::uint8_t* signature64);
Mac mac(const SessionKey& key, const Bytes& message);
// `n`: how many of the MAC's bytes were sent (16, or 8 on the host's streams).
bool verify_mac(const SessionKey& key, const Bytes& message, const std::uint8_t* mac, std::size_t n = 16);

// Fills `out` with random bytes (libsodium's randombytes: the system's CSPRNG).
void random_bytes(std::uint8_t* out, std::size_t n);
std::uint64_t random_u64();

// What a person compares and pins: BLAKE2b-128 of the public key as eight groups of four hex
// digits, e.g. "3f2a 9c01 ...".
std::string fingerprint(const PublicKey& key);
// Whether `given` names `key`'s fingerprint: spaces, colons and case ignored, all 32 digits.
bool fingerprint_matches(std::string_view given, const PublicKey& key);
// Whether `given` is a fingerprint at all (32 hex digits once spaces and colons are dropped).
bool is_fingerprint(std::string_view given);

std::string to_hex(const std::uint8_t* bytes, std::size_t n);
// False where `text` is not exactly 2 n hex digits.
bool from_hex(std::string_view text, std::uint8_t* out, std::size_t n);

}  // namespace kenka::net
