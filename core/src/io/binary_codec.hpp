// Little-endian binary writing and checked reading: the replay's chunks (io/replay.cpp) and the
// State in them (io/state_codec.cpp). Numbers are written as their bytes; a reader that runs out
// of bytes, or meets a count larger than the bytes left could hold, throws ReplayError naming
// its source and the byte.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "kenka/math.hpp"

namespace kenka::detail {

// The numbers as bytes, for any sink with raw(p, n): BinaryOut appends them, state_codec.cpp's
// comparer checks them against bytes already there.
template <class Sink>
struct ByteWriter {
  void u8(std::uint8_t v) { sink().raw(&v, 1); }
  void u32(std::uint32_t v) { sink().raw(&v, 4); }
  void i32(std::int32_t v) { sink().raw(&v, 4); }
  void u64(std::uint64_t v) { sink().raw(&v, 8); }
  void i64(std::int64_t v) { sink().raw(&v, 8); }
  void f64(double v) { sink().raw(&v, 8); }
  void vec3(const Vec3& v) {
    f64(v.x());
    f64(v.y());
    f64(v.z());
  }
  void vec2(const Vec2& v) {
    f64(v.x());
    f64(v.y());
  }

 private:
  Sink& sink() { return static_cast<Sink&>(*this); }
};

struct BinaryOut : ByteWriter<BinaryOut> {
  std::string b;
  void raw(const void* p, std::size_t n) {
    if (n != 0) b.append(static_cast<const char*>(p), n);
  }
  void f32s(const std::vector<float>& v) {
    u64(v.size());
    raw(v.data(), v.size() * sizeof(float));
  }
  void str(const std::string& s) {
    u64(s.size());
    raw(s.data(), s.size());
  }
};

struct BinaryIn {
  const std::string& b;
  std::size_t at = 0;
  std::string source;
  std::uint64_t base = 0;  // file offset of b[0], for messages
  // Throws ReplayError "source: byte N: what".
  [[noreturn]] void fail(const std::string& what) const;
  void raw(void* p, std::size_t n) {
    if (b.size() - at < n) fail("the data ends early");
    if (n == 0) return;  // an empty vector's data() may be null, which memcpy must not be given
    std::memcpy(p, b.data() + at, n);
    at += n;
  }
  template <class T>
  T number() {
    T v;
    raw(&v, sizeof v);
    return v;
  }
  std::uint8_t u8() { return number<std::uint8_t>(); }
  std::uint32_t u32() { return number<std::uint32_t>(); }
  std::int32_t i32() { return number<std::int32_t>(); }
  std::uint64_t u64() { return number<std::uint64_t>(); }
  std::int64_t i64() { return number<std::int64_t>(); }
  double f64() { return number<double>(); }
  // A u64 count of items of at least `item_bytes` each; fails where the bytes left cannot hold them.
  std::uint64_t count(std::size_t item_bytes);
  std::vector<float> f32s();
  Vec3 vec3() {
    const double x = f64(), y = f64(), z = f64();
    return Vec3(x, y, z);
  }
  Vec2 vec2() {
    const double x = f64(), y = f64();
    return Vec2(x, y);
  }
  std::string str();
};

}  // namespace kenka::detail
