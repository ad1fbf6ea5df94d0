// A keyframe's wind in byte planes (issue #34, io/keyframe_planes.*): the State's bytes come back
// exactly, the floats' high bytes stand together (what makes them compress), and counts that do
// not fit the bytes are refused, not followed.
#include "io/keyframe_planes.hpp"

#include <gtest/gtest.h>

#include "io/zstd_frame.hpp"
#include "kenka/bots.hpp"
#include "kenka/replay.hpp"
#include "tests/fixture.hpp"

namespace kenka::detail {
namespace {

std::string match_state() {
  Match m = make_match(test::short_match("pocket", {"fighter", "flier"}, 3.0), test::aero());
  for (int t = 0; t < 60; ++t) {
    Inputs in;
    for (int i = 0; i < 2; ++i) in.players.push_back(bot_input(BotKind::Fighter, m.model, m.state, i, BotSettings{}));
    step(m.model, m.state, in, m.workspace);
  }
  return serialize_state(m.state);
}

TEST(KeyframePlanes, TheStateComesBackExactly) {
  const std::string state = match_state();
  const std::string planes = to_planes(state);
  EXPECT_EQ(planes.size(), state.size());
  EXPECT_NE(planes, state);
  std::string back;
  EXPECT_EQ(from_planes(planes, back), "");
  EXPECT_EQ(back, state);
  // The first array's floats: its first plane is their lowest bytes, in order.
  std::uint64_t n;
  std::memcpy(&n, state.data() + 8, 8);
  ASSERT_GT(n, 2u);
  EXPECT_EQ(planes[16 + 1], state[16 + 4]);      // float 1's byte 0
  EXPECT_EQ(planes[16 + 3 * n], state[16 + 3]);  // float 0's byte 3 (sign and exponent)
}

TEST(KeyframePlanes, TheWindCompressesBetterInPlanes) {
  const std::string state = match_state();
  EXPECT_LT(zstd_compress(to_planes(state), {}, 3).size(), zstd_compress(state, {}, 3).size());
}

TEST(KeyframePlanes, CountsThatDoNotFitAreRefused) {
  std::string state = match_state();
  std::string out;
  std::string bad = state;
  const std::uint64_t huge = 1ull << 60;
  std::memcpy(bad.data() + 8, &huge, 8);
  EXPECT_EQ(from_planes(bad, out), "the wind's counts do not fit the keyframe");
  EXPECT_EQ(from_planes(state.substr(0, 12), out), "the wind's counts do not fit the keyframe");
  EXPECT_EQ(from_planes("", out), "the wind's counts do not fit the keyframe");
  EXPECT_THROW(to_planes(bad), std::invalid_argument);
}

}  // namespace
}  // namespace kenka::detail
