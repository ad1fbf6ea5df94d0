// The State's fields, listed once, as MuJoCo's mjxmacro.h lists mjData's. The state hash
// (step/state_hash.cpp, the wind's hash with it) and the keyframe's bytes (io/state_codec.cpp,
// written and read) walk these lists and nothing else, so a field listed here is hashed,
// written and read alike, and a member that a struct gains without being listed here fails the
// test StateFields.* (tests/core/state_fields_test.cpp, which says how to add one).
//
// visit_fields(x, v) calls field(v, x.member, rules) for each member of x in the order the
// struct declares them, which is the order the keyframe writes them (docs/replay-format.md,
// "The State"). The hash takes them in that order too, but where HashOrder<T> (below) says
// otherwise. A field's rules say how the keyframe counts a sequence (Length) and how the hash
// takes the field (Hashed); a field without them is a number, a vector or a listed struct,
// written, read and hashed whole.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "kenka/world.hpp"

namespace kenka {

// How the keyframe counts a sequence: with a u64 of its own, or as many as an earlier one has.
struct Length {
  enum Kind : std::uint8_t {
    Own,       // its own u64 count
    Same,      // no count: `n` items, the count of a sequence before it (read already)
    Segments,  // its own u64 count, which must be `n` - 1, or 0 with `n` (a chain's segments)
  } kind = Own;
  std::size_t n = 0;
  // Own, Segments: an item takes at least this many bytes, so the reader refuses a count larger
  // than the bytes left could hold before it allocates.
  std::size_t least_bytes = 1;

  static constexpr Length own(std::size_t least_bytes) { return {Own, 0, least_bytes}; }
  static constexpr Length same_as(std::size_t n) { return {Same, n, 0}; }
  static constexpr Length segments(std::size_t nodes, std::size_t least_bytes) {
    return {Segments, nodes, least_bytes};
  }
};

// How the state hash takes a field. Numbers go in as their bytes (doubles and floats with -0 as
// +0), a sequence as its items without its length, a struct as its listed fields.
struct Hashed {
  enum Kind : std::uint8_t {
    Whole,       // as above
    WithLength,  // a sequence: its length (u64) first
    Text,        // not the field but the bytes of `text` (a flag that says it is set)
    Apart,       // the field's own hash (as above, from a fresh FNV-1a), taken as 8 bytes
    Not,         // left out
  } kind = Whole;
  // Taken only where this holds (an Apart field is taken as 0 where it does not).
  bool when = true;
  const char* text = nullptr;

  static constexpr Hashed with_length() { return {WithLength}; }
  static constexpr Hashed only_if(bool holds) { return {Whole, holds}; }
  static constexpr Hashed text_if(const char* text, bool holds) { return {Text, holds, text}; }
  static constexpr Hashed apart(bool holds) { return {Apart, holds}; }
  static constexpr Hashed no() { return {Not}; }
};

// One entry of a list: what every visitor is called with.
template <class V, class F>
void field(V& v, F& f, const Length& length = {}, const Hashed& hashed = {}) {
  v(f, length, hashed);
}
template <class V, class F>
void field(V& v, F& f, const Hashed& hashed) {
  v(f, Length{}, hashed);
}

// The order the hash takes a struct's fields in, by their places in its list (from 0), where it
// is not the list's: the hash has always taken a hook's side with its ids, and a flier's
// overload before its wear, and every recorded hash depends on it.
template <class T>
struct HashOrder {
  static constexpr std::array<int, 0> order{};
};

// S is T or const T.
template <class S, class T>
concept Of = std::same_as<std::remove_const_t<S>, T>;

// The lists: each struct's members in the order world.hpp and the headers it includes declare them.

template <Of<WindGridState> S, class V>
void visit_fields(S& w, V& v) {
  field(v, w.u, Length::own(sizeof(float)));
  field(v, w.v, Length::own(sizeof(float)));
  field(v, w.w, Length::own(sizeof(float)));
  field(v, w.pressure, Length::own(sizeof(float)));
  field(v, w.steps);
  // Not hashed, as it never was: the wind's clock goes on by the model's wind step with `steps`.
  field(v, w.time_s, Hashed::no());
}

template <Of<KiteBodyState> S, class V>
void visit_fields(S& k, V& v) {
  field(v, k.x);
  field(v, k.v);
  field(v, k.q);  // w, x, y, z
  field(v, k.w_body);
  field(v, k.spar_load_n);
  field(v, k.span_ratio);
  // Not hashed: the aerodynamics write it each substep for the reports, and nothing reads it.
  field(v, k.angle_of_attack_deg, Hashed::no());
}

template <Of<ChainState> S, class V>
void visit_fields(S& c, V& v) {
  field(v, c.x, Length::own(48), Hashed::with_length());  // a node: 48 bytes, its x and its v
  field(v, c.v, Length::same_as(c.x.size()));
  field(v, c.rest_m, Length::segments(c.x.size(), 8));
  field(v, c.material_m, Length::same_as(c.x.size()));
  // Not hashed, as it never was, though the tension predictor and the overload count read it:
  // two states apart only here hash alike (left so, or every recorded hash would change).
  field(v, c.tension_n, Length::own(8), Hashed::no());
}

template <Of<WearSpot> S, class V>
void visit_fields(S& w, V& v) {
  field(v, w.bin);
  field(v, w.worn_m3);
  field(v, w.last_cutter);
}

// A WearRecord is not listed: its spots, in order, are what it holds (its stretches are how it
// keeps them), so each visitor takes it as the sequence of its spots.

template <Of<FlierState> S, class V>
void visit_fields(S& f, V& v) {
  field(v, f.kite);
  field(v, f.line);
  field(v, f.tails, Length::own(24));  // an empty chain: its three counts
  field(v, f.hand);
  field(v, f.hand_v);
  field(v, f.reel_material_m);
  // The fight's parts go into the hash only where present, so that a lone flier hashes as it
  // always has.
  field(v, f.line_cut, Hashed::text_if("cut", f.line_cut));
  field(v, f.remnant, Hashed::only_if(f.line_cut));
  field(v, f.wear, Length::own(20));
  field(v, f.overload_ticks, Hashed::only_if(f.overload_ticks != 0));
}
template <>
struct HashOrder<FlierState> {
  static constexpr std::array order{0, 1, 2, 3, 4, 5, 6, 7, 9, 8};  // the overload before the wear
};

template <Of<Hook> S, class V>
void visit_fields(S& h, V& v) {
  field(v, h.flier_a);
  field(v, h.chain_a);
  field(v, h.flier_b);
  field(v, h.chain_b);
  field(v, h.s_a_m);
  field(v, h.s_b_m);
  field(v, h.side);
  field(v, h.since_tick);
}
template <>
struct HashOrder<Hook> {
  static constexpr std::array order{0, 1, 2, 3, 6, 4, 5, 7};  // the side after the ids
};

template <Of<ContactState> S, class V>
void visit_fields(S& c, V& v) {
  field(v, c.hooks, Length::own(44));
}

template <Of<PlayerState> S, class V>
void visit_fields(S& p, V& v) {
  field(v, p.x);
  field(v, p.v);
  field(v, p.workspace_m);
  field(v, p.connected);
}

template <Of<MatchProgress> S, class V>
void visit_fields(S& p, V& v) {
  field(v, p.started);
  field(v, p.over);
  field(v, p.score, Length::own(8));
  field(v, p.down, Length::own(1));
}

template <Of<State> S, class V>
void visit_fields(S& s, V& v) {
  field(v, s.tick);
  field(v, s.wind, Hashed::apart(!s.wind.u.empty()));  // wind_state_hash(), 0 without a grid
  field(v, s.fliers, Length::own(100));
  field(v, s.contacts);
  field(v, s.players, Length::own(57));
  field(v, s.progress, Hashed::only_if(s.progress.started));  // the match's, absent for a lone flier
}

// What the visitors tell apart.
namespace detail {
struct NoVisit {
  template <class F>
  void operator()(F&, const Length&, const Hashed&) {}
};
template <class T>
inline constexpr bool is_vector = false;
template <class T, class A>
inline constexpr bool is_vector<std::vector<T, A>> = true;
template <class T>
inline constexpr bool unknown_field = false;
}  // namespace detail

// A struct with a list above.
template <class T>
concept Listed = requires(T& x, detail::NoVisit& v) {
  visit_fields(x, v);
};

}  // namespace kenka
