// What the libFuzzer harnesses share (issue #34, tests/fuzz/README.md): the source tree's assets
// as KENKA_ASSETS, a little-endian byte reader for harnesses that build a struct from the fuzz
// bytes (and its writer, for the seed tool), the replay's chunk checksums fixed up, and a note
// of what became of an input (KENKA_FUZZ_VERBOSE). The fixed keys are in fuzz_keys.hpp.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#ifndef KENKA_FUZZ_ASSETS
#error "KENKA_FUZZ_ASSETS: the source tree's assets/ (tests/fuzz/CMakeLists.txt defines it)"
#endif

namespace kenka::fuzz {

inline std::string assets() {
  return KENKA_FUZZ_ASSETS;
}

// Replays and configs name their arena and kites; they are found in the source tree's assets,
// whose files the golden replays' hashes match.
inline void use_source_assets() {
  setenv("KENKA_ASSETS", KENKA_FUZZ_ASSETS, 1);
}

// With KENKA_FUZZ_VERBOSE set, a harness says what became of each input (on stderr): to see
// whether a seed reaches what it is meant to. Off while fuzzing.
inline bool verbose() {
  static const bool v = std::getenv("KENKA_FUZZ_VERBOSE") != nullptr;
  return v;
}
inline void note(const std::string& what) {
  if (verbose()) std::fprintf(stderr, "fuzz: %s\n", what.c_str());
}

// Reads little-endian numbers and bytes in order; past the end it gives zeros (and `ended`).
struct Reader {
  const std::uint8_t* p;
  std::size_t n, at = 0;
  bool ended = false;
  Reader(const std::uint8_t* data, std::size_t size) : p(data), n(size) {}
  template <typename T>
  T take() {
    T v{};
    if (n - at < sizeof(T)) {
      ended = true;
      at = n;
      return v;
    }
    std::memcpy(&v, p + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  // Up to `count` bytes into `out` (fewer at the end).
  std::size_t bytes(void* out, std::size_t count) {
    const std::size_t k = std::min(count, n - at);
    if (k < count) ended = true;
    if (k) std::memcpy(out, p + at, k);
    at += k;
    return k;
  }
  std::size_t left() const { return n - at; }
};

// The reverse of Reader, for the seed tool.
struct Writer {
  std::vector<std::uint8_t> b;
  template <typename T>
  void put(const T& v) {
    const auto* q = reinterpret_cast<const std::uint8_t*>(&v);
    b.insert(b.end(), q, q + sizeof(T));
  }
  void bytes(const void* q, std::size_t k) {
    const auto* c = static_cast<const std::uint8_t*>(q);
    b.insert(b.end(), c, c + k);
  }
};

// CRC-32 (IEEE 802.3), as the replay's chunks carry it (docs/replay-format.md).
inline std::uint32_t crc32(const char* data, std::size_t n) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t crc = ~0u;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ static_cast<unsigned char>(data[i])) & 0xffu] ^ (crc >> 8);
  return ~crc;
}

// The replay with every whole chunk's checksum made right, as an attacker who edits a replay
// makes it: without this a mutated chunk never gets past its checksum.
inline std::string fix_replay_checksums(std::string b) {
  std::size_t at = 8;
  while (at < b.size() && b.size() - at >= 8) {
    std::uint32_t length;
    std::memcpy(&length, b.data() + at + 4, 4);
    if (b.size() - at < 12 + static_cast<std::size_t>(length)) break;
    const std::uint32_t crc = crc32(b.data() + at, 8 + static_cast<std::size_t>(length));
    std::memcpy(b.data() + at + 8 + length, &crc, 4);
    at += 12 + static_cast<std::size_t>(length);
  }
  return b;
}

}  // namespace kenka::fuzz
