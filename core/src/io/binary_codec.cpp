#include "io/binary_codec.hpp"

#include <algorithm>

#include "kenka/replay.hpp"

namespace kenka::detail {

void BinaryIn::fail(const std::string& what) const {
  throw ReplayError(source + ": byte " + std::to_string(base + at) + ": " + what);
}

std::uint64_t BinaryIn::count(std::size_t item_bytes) {
  const std::uint64_t n = u64();
  if (n > (b.size() - at) / std::max<std::size_t>(item_bytes, 1))
    fail("a count of " + std::to_string(n) + " is larger than the data");
  return n;
}

std::vector<float> BinaryIn::f32s() {
  std::vector<float> v(count(sizeof(float)));
  raw(v.data(), v.size() * sizeof(float));
  return v;
}

std::string BinaryIn::str() {
  std::string s(count(1), '\0');
  raw(s.data(), s.size());
  return s;
}

}  // namespace kenka::detail
