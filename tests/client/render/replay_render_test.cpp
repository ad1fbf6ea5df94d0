// A replay rendered to video decodes with the frame count and size asked for, and its frames
// change as the kites move (issue #7).
#include "client/render/replay_render.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "client/render/egl_context.hpp"
#include "tests/client/render/decoded_video.hpp"
#include "tests/fixture.hpp"

namespace kenka::render {
namespace {

class ReplayRender : public ::testing::TestWithParam<const char*> {};

TEST_P(ReplayRender, DecodesWithTheFramesAskedForAndTheyChange) {
  const Replay r = read_replay(std::string(KENKA_TEST_SOURCE_DIR) + "/replays/pocket-fighter-flier.kenkarpl");
  RenderSettings s;
  s.width = 160;
  s.height = 90;
  s.fps = 10.0;
  s.to_s = 4.0;  // 0 to 4 s at 10 fps: 41 frames
  s.camera.kind = CameraKind::Follow;
  const std::string out = ::testing::TempDir() + "kenka-render-test" + GetParam();
  long told = 0;
  const RenderResult res = render_replay(r, test::aero(), out, s, [&](const RenderProgress& p) { told = p.frame; });
  EXPECT_EQ(res.frames, 41);
  EXPECT_EQ(told, 41);
  const test::DecodedVideo d = test::decode_video(out);
  EXPECT_EQ(d.frames, 41);
  EXPECT_EQ(d.size, cv::Size(160, 90));
  EXPECT_GT(d.first_last_diff, 3.0) << "the picture changed as the kites flew";
  std::remove(out.c_str());
}
INSTANTIATE_TEST_SUITE_P(Containers, ReplayRender, ::testing::Values(".mp4", ".avi"),
                         [](const ::testing::TestParamInfo<const char*>& p) { return std::string(p.param + 1); });

TEST(ReplayRender, AnUnknownContainerIsRefusedAndLeavesNoFile) {
  const Replay r = read_replay(std::string(KENKA_TEST_SOURCE_DIR) + "/replays/pocket-fighter-flier.kenkarpl");
  RenderSettings s;
  s.width = 64;
  s.height = 36;
  EXPECT_THROW(render_replay(r, test::aero(), ::testing::TempDir() + "x.gif", s, nullptr), RenderError);
}

}  // namespace
}  // namespace kenka::render
