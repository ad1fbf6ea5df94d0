// The list of the State's fields (core/src/io/state_fields.hpp), which the state hash and the
// keyframes walk, against the structs themselves: every member listed, once, in its place.
//
// When this fails, a struct of the State has gained (or lost) a member that its visit_fields
// does not list. Add it to the list where the struct declares it, with its rules: a sequence
// says how the keyframe counts it (Length), and a field the hash must leave out, or take only
// where present, says so (Hashed). The state hash, serialize_state and deserialize_state then
// take it with no more code. The keyframe's bytes change with it, so describe it in
// docs/replay-format.md, raise kReplayVersion (kenka/replay.hpp) and remake the golden replays
// (scripts/make-golden-replays.sh); the state hash changes too, unless the field is
// Hashed::no(). A struct with a HashOrder needs its new place there as well.
#include "io/state_fields.hpp"

#include <cxxabi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <numeric>
#include <set>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

namespace kenka {
namespace {

// Converts to anything: T{Anything{}, ...} compiles with up to as many as T has members.
struct Anything {
  template <class T>
  operator T() const;
};

// How many members the aggregate T has (each initialised from its own Anything, so no braces
// are elided into a member that is itself a struct).
template <class T, class... Given>
constexpr std::size_t members() {
  if constexpr (requires { T{std::declval<Given>()..., Anything{}}; }) {
    return members<T, Given..., Anything>();
  } else {
    return sizeof...(Given);
  }
}

// Where in the struct each listed field lies.
struct Places {
  const char* base;
  std::vector<std::ptrdiff_t> at;
  template <class F>
  void operator()(const F& f, const Length&, const Hashed&) {
    at.push_back(reinterpret_cast<const char*>(&f) - base);
  }
};

template <class T>
void expect_every_member_listed_in_order(const std::string& name) {
  const T x{};
  Places places{reinterpret_cast<const char*>(&x), {}};
  visit_fields(x, places);
  const std::vector<std::ptrdiff_t>& at = places.at;
  EXPECT_EQ(at.size(), members<T>()) << name << " has " << members<T>() << " members and its visit_fields lists "
                                     << at.size() << " (see the top of this file)";
  for (std::size_t i = 0; i < at.size(); ++i) {
    EXPECT_TRUE(at[i] >= 0 && at[i] < static_cast<std::ptrdiff_t>(sizeof(T)))
        << name << ": listed field " << i << " is not one of its members";
    if (i > 0) {
      EXPECT_LT(at[i - 1], at[i]) << name << ": listed field " << i
                                  << " is listed twice or out of the order the struct declares it in";
    }
  }
  constexpr auto order = HashOrder<T>::order;
  if constexpr (!order.empty()) {
    std::vector<int> sorted(order.begin(), order.end());
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> places_in_list(at.size());
    std::iota(places_in_list.begin(), places_in_list.end(), 0);
    EXPECT_EQ(sorted, places_in_list) << name << ": its HashOrder does not name each listed field once";
  }
}

std::string name_of(const std::type_info& t) {
  int status = 0;
  char* name = abi::__cxa_demangle(t.name(), nullptr, nullptr, &status);
  const std::string out = status == 0 ? name : t.name();
  std::free(name);
  return out;
}

// Every listed struct the State holds, found by walking the lists from State down (through
// vectors and wear records to their items), each checked once.
struct EveryStruct {
  std::set<std::string> seen;
  template <class F>
  void operator()(const F&, const Length&, const Hashed&) {
    check<F>();
  }
  template <class F>
  void check() {
    if constexpr (Listed<const F>) {
      if (!seen.insert(name_of(typeid(F))).second) return;
      expect_every_member_listed_in_order<F>(name_of(typeid(F)));
      const F x{};
      visit_fields(x, *this);
    } else if constexpr (detail::is_vector<F>) {
      check<typename F::value_type>();
    } else if constexpr (std::is_same_v<F, WearRecord>) {
      check<WearSpot>();
    }
  }
};

TEST(StateFields, EveryMemberOfEveryStructOfTheStateIsListedOnceInItsPlace) {
  EveryStruct every;
  every.check<State>();
  // State, WindGridState, FlierState, KiteBodyState, ChainState, WearSpot, ContactState, Hook,
  // PlayerState, MatchProgress, and any added since.
  EXPECT_GE(every.seen.size(), 10u);
}

// A WearRecord is no aggregate: the visitors take it as its spots, and its members (the
// stretches the spots are kept in, their count) are found again from them. A member that is
// not must be written, read and hashed too: list it, and change this.
TEST(StateFields, AWearRecordHoldsNothingButItsSpots) {
  EXPECT_EQ(sizeof(WearRecord), sizeof(std::vector<WearSpot>) + sizeof(std::size_t));
}

}  // namespace
}  // namespace kenka
