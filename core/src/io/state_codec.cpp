// The whole State as bytes and back: a replay's keyframes (docs/replay-format.md, "The State"),
// field by field as io/state_fields.hpp lists them.
#include <algorithm>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/binary_codec.hpp"
#include "io/state_fields.hpp"
#include "kenka/replay.hpp"

namespace kenka {

using detail::BinaryIn;
using detail::BinaryOut;

namespace {

// Numbers as their bytes (a flag as one byte, 0 or 1), vectors and quaternions as their
// components (a quaternion w, x, y, z), a sequence as its count (unless its Length says it has
// an earlier one's) and its items, a struct as its fields.
template <class Out>
struct Writer {
  Out& o;

  template <class F>
  void operator()(const F& f, const Length& length, const Hashed&) {
    if constexpr (Listed<const F>) {
      visit_fields(f, *this);
    } else if constexpr (detail::is_vector<F>) {
      if (length.kind != Length::Same) o.u64(f.size());
      using Item = typename F::value_type;
      if constexpr (std::is_arithmetic_v<Item> && !std::is_same_v<Item, bool>) {
        o.raw(f.data(), f.size() * sizeof(Item));
      } else {
        for (const Item& item : f) (*this)(item, Length{}, Hashed{});
      }
    } else if constexpr (std::is_same_v<F, WearRecord>) {
      o.u64(f.size());
      for (const WearSpot& w : f) visit_fields(w, *this);
    } else {
      put(f);
    }
  }

  template <class F>
  void put(const F& x) {
    if constexpr (std::is_same_v<F, bool>) {
      o.u8(x ? 1 : 0);
    } else if constexpr (std::is_arithmetic_v<F>) {
      o.raw(&x, sizeof x);
    } else if constexpr (std::is_same_v<F, Vec3>) {
      o.vec3(x);
    } else if constexpr (std::is_same_v<F, Vec2>) {
      o.vec2(x);
    } else if constexpr (std::is_same_v<F, Quat>) {
      o.f64(x.w());
      o.f64(x.x());
      o.f64(x.y());
      o.f64(x.z());
    } else {
      static_assert(
          detail::unknown_field<F>,
          "a State field of a type the keyframe cannot write: a struct needs a visit_fields (io/state_fields.hpp)");
    }
  }
};

// The same back, checked: a count larger than the bytes left could hold, a chain's segments
// that do not match its nodes, wear spots out of order and bytes left over are refused. Items
// are read one by one, so that a keyframe cut short is reported at the item it ends in; the
// wind's floats in one go, reported at their start.
struct Reader {
  BinaryIn& in;

  template <class F>
  void operator()(F& f, const Length& length, const Hashed&) {
    if constexpr (Listed<F>) {
      visit_fields(f, *this);
    } else if constexpr (detail::is_vector<F>) {
      std::size_t n = length.n;
      if (length.kind != Length::Same) n = in.count(length.least_bytes);
      if (length.kind == Length::Segments && n + 1 != length.n && !(n == 0 && length.n == 0)) {
        in.fail("a chain's segments do not match its nodes");
      }
      f.resize(n);
      using Item = typename F::value_type;
      if constexpr (std::is_same_v<Item, float>) {
        in.raw(f.data(), f.size() * sizeof(Item));  // the wind's, a million or so: in one go
      } else {
        for (Item& item : f) (*this)(item, Length{}, Hashed{});
      }
    } else if constexpr (std::is_same_v<F, WearRecord>) {
      std::vector<WearSpot> spots(in.count(length.least_bytes));
      for (WearSpot& w : spots) visit_fields(w, *this);
      if (!f.assign(std::move(spots))) in.fail("a line's wear spots are not in order of their bins");
    } else {
      get(f);
    }
  }

  template <class F>
  void get(F& x) {
    if constexpr (std::is_same_v<F, bool>) {
      x = in.u8() != 0;
    } else if constexpr (std::is_arithmetic_v<F>) {
      x = in.number<F>();
    } else if constexpr (std::is_same_v<F, Vec3>) {
      x = in.vec3();
    } else if constexpr (std::is_same_v<F, Vec2>) {
      x = in.vec2();
    } else if constexpr (std::is_same_v<F, Quat>) {
      const double w = in.f64(), a = in.f64(), b = in.f64(), c = in.f64();
      x = Quat(w, a, b, c);
    } else {
      static_assert(
          detail::unknown_field<F>,
          "a State field of a type the keyframe cannot read: a struct needs a visit_fields (io/state_fields.hpp)");
    }
  }
};

}  // namespace

// The bytes a Writer would write, compared as they come with bytes already there.
struct CompareOut : detail::ByteWriter<CompareOut> {
  explicit CompareOut(const std::string& e) : expect(e) {}
  const std::string& expect;
  std::size_t at = 0;
  bool same = true;
  void raw(const void* p, std::size_t n) {
    if (same && (expect.size() - std::min(at, expect.size()) < n || (n != 0 && std::memcmp(expect.data() + at, p, n))))
      same = false;
    at += n;
  }
};

std::string serialize_state(const State& s) {
  BinaryOut o;
  Writer<BinaryOut> w{o};
  visit_fields(s, w);
  return o.b;
}

bool serializes_to(const State& s, const std::string& bytes) {
  CompareOut o{bytes};
  Writer<CompareOut> w{o};
  visit_fields(s, w);
  return o.same && o.at == bytes.size();
}

State deserialize_state(const std::string& bytes, const std::string& source) {
  BinaryIn in{bytes, 0, source};
  State s;
  Reader r{in};
  visit_fields(s, r);
  if (in.at != bytes.size()) in.fail("bytes left over after the state");
  return s;
}

}  // namespace kenka
