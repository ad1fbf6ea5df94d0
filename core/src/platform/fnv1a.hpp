// FNV-1a, 64 bits (Fowler, Noll and Vo): the state hash and the wind's (step/state_hash.cpp)
// and the replay config's hashes of the asset files (io/match_config_text.cpp). A checksum of
// bytes in their order, not a defence against anyone choosing them.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace kenka {

// The hashes take numbers as their bytes in memory, as the replays write them: little-endian.
static_assert(std::endian::native == std::endian::little, "kenka's hashes and replays assume a little-endian machine");

struct Fnv1a {
  static constexpr std::uint64_t kOffsetBasis = 1469598103934665603ull;
  static constexpr std::uint64_t kPrime = 1099511628211ull;
  std::uint64_t h = kOffsetBasis;
  // The bytes at `p`, in memory order.
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= kPrime;
    }
  }
};

inline std::uint64_t fnv1a(std::string_view s) {
  Fnv1a f;
  f.bytes(s.data(), s.size());
  return f.h;
}

}  // namespace kenka
