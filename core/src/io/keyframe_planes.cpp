#include "io/keyframe_planes.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace kenka::detail {

namespace {

constexpr std::size_t kTickBytes = 8;
constexpr int kWindArrays = 4;  // u, v, w, pressure: each a u64 count and its floats

// Where each array's floats start and how many: false where the counts run past the bytes.
bool arrays_of(const std::string& b, std::size_t (&at)[kWindArrays], std::uint64_t (&n)[kWindArrays]) {
  std::size_t pos = kTickBytes;
  for (int a = 0; a < kWindArrays; ++a) {
    if (b.size() - std::min(b.size(), pos) < 8) return false;
    std::memcpy(&n[a], b.data() + pos, 8);
    pos += 8;
    if (n[a] > (b.size() - pos) / 4) return false;
    at[a] = pos;
    pos += static_cast<std::size_t>(n[a]) * 4;
  }
  return true;
}

}  // namespace

std::string to_planes(const std::string& state) {
  std::size_t at[kWindArrays];
  std::uint64_t n[kWindArrays];
  if (!arrays_of(state, at, n)) throw std::invalid_argument("a keyframe that does not begin as a State does");
  std::string out = state;
  for (int a = 0; a < kWindArrays; ++a) {
    const char* src = state.data() + at[a];
    char* dst = out.data() + at[a];
    for (std::size_t i = 0; i < n[a]; ++i)
      for (std::size_t k = 0; k < 4; ++k) dst[k * n[a] + i] = src[4 * i + k];
  }
  return out;
}

std::string from_planes(const std::string& stored, std::string& state) {
  std::size_t at[kWindArrays];
  std::uint64_t n[kWindArrays];
  // The counts stand where they were: planes move only the floats' bytes.
  if (!arrays_of(stored, at, n)) return "the wind's counts do not fit the keyframe";
  state = stored;
  for (int a = 0; a < kWindArrays; ++a) {
    const char* src = stored.data() + at[a];
    char* dst = state.data() + at[a];
    for (std::size_t i = 0; i < n[a]; ++i)
      for (std::size_t k = 0; k < 4; ++k) dst[4 * i + k] = src[k * n[a] + i];
  }
  return "";
}

}  // namespace kenka::detail
