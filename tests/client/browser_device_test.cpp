// The browser as a device (issue #32): its one message, decoded as the page sends it and
// refused in every other shape a hostile or broken page could send (wrong types, sizes, keys,
// NaN and infinities written as numbers JSON does not have, out of the workspace, too many
// buttons), with nothing changed by a refused one; and a page gone stops the reel where the hand
// is. A deterministic mutation sweep over a valid message checks that no byte change gets a
// value outside the workspace past the decoder.
#include "client/browser_device.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "kenka/haptics/input_devices.hpp"
#include "kenka/rng.hpp"

namespace kenka::client {
namespace {

TEST(BrowserDevice, TakesThePagesStylusAndButtons) {
  BrowserDevice d;
  EXPECT_FALSE(d.ever_controlled());
  ASSERT_TRUE(d.take(R"({"stylus":[0.01,-0.02,0.005],"buttons":1})"));
  const haptics::DeviceReading r = d.reading();
  EXPECT_DOUBLE_EQ(r.position_m.x(), 0.01);
  EXPECT_DOUBLE_EQ(r.position_m.y(), -0.02);
  EXPECT_DOUBLE_EQ(r.position_m.z(), 0.005);
  EXPECT_EQ(r.buttons, haptics::kButton1);
  EXPECT_TRUE(d.ever_controlled());
  EXPECT_FALSE(d.displays_force());
  // The page goes: the hand stays, the reel stops.
  d.page_gone();
  EXPECT_DOUBLE_EQ(d.reading().position_m.x(), 0.01);
  EXPECT_EQ(d.reading().buttons, 0u);
}

TEST(BrowserDevice, RefusesEveryOtherShapeAndChangesNothing) {
  const Vec3 half = haptics::no_force_limits().workspace_half_m;
  const std::string over = std::to_string(half.x() * 1.01);
  const char* bad[] = {
      "",
      "null",
      "[]",
      "\"stylus\"",
      "{",
      R"({"stylus":[0,0,0]})",
      R"({"buttons":0})",
      R"({"stylus":[0,0],"buttons":0})",
      R"({"stylus":[0,0,0,0],"buttons":0})",
      R"({"stylus":["0",0,0],"buttons":0})",
      R"({"stylus":[0,0,null],"buttons":0})",
      R"({"stylus":{"x":0},"buttons":0})",
      R"({"stylus":[0,0,0],"buttons":3})",
      R"({"stylus":[0,0,0],"buttons":-1})",
      R"({"stylus":[0,0,0],"buttons":1.5})",
      R"({"stylus":[0,0,0],"buttons":true})",
      R"({"stylus":[0,0,0],"buttons":0,"extra":1})",
      R"({"stylus":[NaN,0,0],"buttons":0})",
      R"({"stylus":[Infinity,0,0],"buttons":0})",
      R"({"stylus":[1e999,0,0],"buttons":0})",
      R"({"stylus":[0,0,0],"buttons":99999999999999999999})",
  };
  BrowserDevice d;
  ASSERT_TRUE(d.take(R"({"stylus":[0.001,0.002,0.003],"buttons":2})"));
  for (const char* b : bad) {
    haptics::DeviceReading r;
    std::string why;
    EXPECT_FALSE(parse_browser_control(b, r, why)) << b;
    EXPECT_FALSE(why.empty()) << b;
    EXPECT_FALSE(d.take(b)) << b;
  }
  EXPECT_FALSE(d.take(R"({"stylus":[)" + over + R"(,0,0],"buttons":0})")) << "just outside the workspace";
  EXPECT_DOUBLE_EQ(d.reading().position_m.z(), 0.003) << "a refused message changed the hand";
  EXPECT_EQ(d.reading().buttons, 2u);
}

TEST(BrowserDevice, NoMutationOfAValidMessageGetsPastTheDecoderOutOfBounds) {
  const Vec3 half = haptics::no_force_limits().workspace_half_m;
  const std::string valid = R"({"stylus":[0.0123,-0.0456,0.0078],"buttons":1})";
  Rng rng(2026);
  int taken = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string m = valid;
    const int edits = 1 + static_cast<int>(rng.uniform(0.0, 4.0));
    for (int e = 0; e < edits; ++e) {
      const auto at = static_cast<std::size_t>(rng.uniform(0.0, static_cast<double>(m.size())));
      const char c = static_cast<char>(static_cast<int>(rng.uniform(0.0, 256.0)));
      const double kind = rng.uniform(0.0, 3.0);
      if (kind < 1.0 && at < m.size())
        m[at] = c;
      else if (kind < 2.0)
        m.insert(m.begin() + static_cast<long>(std::min(at, m.size())), c);
      else if (at < m.size())
        m.erase(at, 1);
    }
    haptics::DeviceReading r;
    std::string why;
    if (!parse_browser_control(m, r, why)) continue;
    ++taken;
    for (int a = 0; a < 3; ++a) {
      ASSERT_TRUE(std::isfinite(r.position_m[a])) << m;
      ASSERT_LE(std::abs(r.position_m[a]), half[a] * (1.0 + 1e-9)) << m;
    }
    ASSERT_LE(r.buttons, 2u) << m;
  }
  EXPECT_GT(taken, 0) << "the sweep never produced a valid message (it tests nothing)";
}

}  // namespace
}  // namespace kenka::client
