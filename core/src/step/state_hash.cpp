// The state hash and the wind's: FNV-1a over the fields io/state_fields.hpp lists, each as its
// Hashed rule says, in the list's order or its HashOrder.
#include <cstring>
#include <type_traits>

#include "io/state_fields.hpp"
#include "kenka/world.hpp"
#include "platform/fnv1a.hpp"

namespace kenka {

namespace {

struct Hasher {
  Fnv1a& f;

  template <class F>
  void operator()(const F& x, const Length&, const Hashed& rule) {
    switch (rule.kind) {
      case Hashed::Not:
        return;
      case Hashed::Text:
        if (rule.when) f.bytes(rule.text, std::strlen(rule.text));
        return;
      case Hashed::Apart: {
        const std::uint64_t own = rule.when ? apart(x) : 0;
        f.bytes(&own, sizeof own);
        return;
      }
      case Hashed::WithLength:
        if constexpr (detail::is_vector<F>) {
          if (!rule.when) return;
          const std::uint64_t n = x.size();
          f.bytes(&n, sizeof n);
        }
        break;
      case Hashed::Whole:
        if (!rule.when) return;
        break;
    }
    take(x);
  }

  template <class F>
  static std::uint64_t apart(const F& x) {
    Fnv1a own;
    Hasher{own}.take(x);
    return own.h;
  }

  template <class F>
  void take(const F& x) {
    if constexpr (Listed<const F>) {
      if constexpr (HashOrder<F>::order.empty()) {
        visit_fields(x, *this);
      } else {
        for (const int wanted : HashOrder<F>::order) {
          Pick pick{*this, wanted};
          visit_fields(x, pick);
        }
      }
    } else if constexpr (detail::is_vector<F> || std::is_same_v<F, WearRecord>) {
      for (const auto& item : x) take(item);
    } else if constexpr (std::is_floating_point_v<F>) {
      F d = x;
      if (d == 0) d = 0;  // +0 and -0 hash alike
      f.bytes(&d, sizeof d);
    } else if constexpr (std::is_arithmetic_v<F>) {
      f.bytes(&x, sizeof x);
    } else if constexpr (std::is_same_v<F, Vec3> || std::is_same_v<F, Vec2>) {
      for (Eigen::Index i = 0; i < x.size(); ++i) take(x[i]);
    } else if constexpr (std::is_same_v<F, Quat>) {
      take(x.w());
      take(x.x());
      take(x.y());
      take(x.z());
    } else {
      static_assert(
          detail::unknown_field<F>,
          "a State field of a type the hash cannot take: a struct needs a visit_fields (io/state_fields.hpp)");
    }
  }

  // Hands on the field at place `wanted` of a list alone.
  struct Pick {
    Hasher& to;
    int wanted;
    int at = 0;
    template <class F>
    void operator()(const F& x, const Length& length, const Hashed& rule) {
      if (at++ == wanted) to(x, length, rule);
    }
  };
};

}  // namespace

std::uint64_t state_hash(const State& s) {
  return Hasher::apart(s);
}

std::uint64_t wind_state_hash(const WindGridState& s) {
  return Hasher::apart(s);
}

Vec3 bridle_world(const FlierModel& flier, const KiteBodyState& kite) {
  return kite.x + kite.q * flier.kite.bridle_body;
}

double hand_tension_n(const FlierState& flier) {
  return flier.line.tension_n.empty() ? 0.0 : flier.line.tension_n.front();
}

double elevation_deg(const FlierState& flier) {
  const Vec3 d = flier.kite.x - flier.hand;
  return std::atan2(d.z(), std::hypot(d.x(), d.y())) * kDegPerRad;
}

}  // namespace kenka
