// The keys the network harnesses sign, MAC and agree sessions with (idl_fuzz.cpp, the seed
// tool): made from fixed seeds, not random, so that a finding happens again when its input is
// run again.
#pragma once

#include <sodium.h>

#include <array>
#include <cstdint>
#include <cstdlib>

#include "protocol/keys.hpp"

namespace kenka::fuzz {

// A signing key made from a fixed seed (not random: a crash found with it happens again).
inline net::SigningKey fixed_signing_key(std::uint8_t tag) {
  if (sodium_init() < 0) std::abort();
  std::array<std::uint8_t, 32> seed{};
  seed.fill(tag);
  std::array<std::uint8_t, 32> pk{};
  std::array<std::uint8_t, 64> sk{};
  crypto_sign_seed_keypair(pk.data(), sk.data(), seed.data());
  net::SigningKey key;
  if (!net::SigningKey::from_secret(sk.data(), key)) std::abort();
  return key;
}

inline net::SessionKey fixed_session_key(std::uint8_t tag) {
  net::SessionKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(tag + 7 * i);
  return k;
}

// A fixed X25519 key pair (the host's for its session agreements).
inline net::KxKey fixed_kx_key(std::uint8_t tag) {
  if (sodium_init() < 0) std::abort();
  std::array<std::uint8_t, 32> seed{};
  seed.fill(tag);
  net::KxKey k;
  crypto_kx_seed_keypair(k.public_key.data(), k.secret.data(), seed.data());
  return k;
}

}  // namespace kenka::fuzz
