// Devices without force: the gamepad through the Linux joystick interface (fed here from a file
// of the kernel's js_event records), the keyboard from a stream of terminal bytes.
#include "kenka/haptics/input_devices.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

namespace kenka::haptics {
namespace {

std::string write_events(const std::vector<JsEvent>& events) {
  char name[] = "/tmp/kenka-js-XXXXXX";
  const int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  EXPECT_EQ(write(fd, events.data(), events.size() * sizeof(JsEvent)),
            static_cast<ssize_t>(events.size() * sizeof(JsEvent)));
  close(fd);
  return name;
}

TEST(GamepadDevice, SticksMoveTheStylusAndButtonsReel) {
  const std::string path = write_events({
      {0, 0, 0x81, 0},     // initial state: button 0 up
      {10, 32767, 2, 0},   // left stick full right
      {11, -16384, 2, 1},  // left stick half up: forward
      {12, -32767, 2, 4},  // right stick full up: raise
      {13, 1, 1, 0},       // button 0 pressed: let line out
  });
  GamepadDevice pad(path);
  pad.poll();
  const DeviceReading r = pad.reading();
  const Vec3 half = no_force_limits().workspace_half_m;
  EXPECT_NEAR(r.position_m.x(), half.x(), 1e-12);
  EXPECT_NEAR(r.position_m.y(), 0.5 * half.y(), 1e-4 * half.y());
  EXPECT_NEAR(r.position_m.z(), half.z(), 1e-12);
  EXPECT_EQ(r.buttons, kButton1);
  EXPECT_EQ(pad.limits().max_continuous_force_n, 0.0) << "a gamepad displays no force";
  std::remove(path.c_str());
}

TEST(GamepadDevice, AMissingPadIsNamed) {
  try {
    GamepadDevice pad("/nonexistent/js9");
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read the gamepad /nonexistent/js9"), std::string::npos) << e.what();
  }
}

TEST(KeyDecoder, ReadsArrowsAndLetters) {
  KeyDecoder d;
  std::vector<Key> keys;
  for (char c : std::string("\x1b[A\x1b[D"
                            "wio c\x1b[Bq"))
    if (auto k = d.feed(c)) keys.push_back(*k);
  const std::vector<Key> want = {Key::Up,       Key::Left,   Key::Raise, Key::ReelIn, Key::ReelOut,
                                 Key::StopReel, Key::Centre, Key::Down,  Key::Quit};
  EXPECT_EQ(keys, want);
}

TEST(KeyboardDevice, KeysStepTheStylusWithinTheWorkspace) {
  int p[2];
  ASSERT_EQ(pipe(p), 0);
  KeyboardDevice kb(p[0]);
  const std::string keys =
      "\x1b[C\x1b[C\x1b[Aw"
      "o";
  ASSERT_EQ(write(p[1], keys.data(), keys.size()), static_cast<ssize_t>(keys.size()));
  kb.poll();
  DeviceReading r = kb.reading();
  EXPECT_NEAR(r.position_m.x(), 2 * KeyboardDevice::kStep_m, 1e-12);
  EXPECT_NEAR(r.position_m.y(), KeyboardDevice::kStep_m, 1e-12);
  EXPECT_NEAR(r.position_m.z(), KeyboardDevice::kStep_m, 1e-12);
  EXPECT_EQ(r.buttons, kButton1);
  // Forty presses forward: the stylus stops at the workspace's edge.
  std::string many;
  for (int i = 0; i < 40; ++i) many += "\x1b[A";
  ASSERT_EQ(write(p[1], many.data(), many.size()), static_cast<ssize_t>(many.size()));
  kb.poll();
  EXPECT_DOUBLE_EQ(kb.reading().position_m.y(), no_force_limits().workspace_half_m.y());
  // q asks to leave, and moves nothing.
  EXPECT_FALSE(kb.wants_to_leave());
  ASSERT_EQ(write(p[1], "q", 1), 1);
  kb.poll();
  EXPECT_TRUE(kb.wants_to_leave());
  EXPECT_DOUBLE_EQ(kb.reading().position_m.y(), no_force_limits().workspace_half_m.y());
  EXPECT_FALSE(kb.displays_force());
  close(p[0]);
  close(p[1]);
}

}  // namespace
}  // namespace kenka::haptics
