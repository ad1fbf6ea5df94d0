// The player's view (issue #32) on its own, fed from a real match stepped here (no network): the
// page and its states over the WebSocket (waiting with the roster, then the picture with the HUD's
// facts and a marker for the other kite), the picture a real JPEG of the asked size drawn by the
// EGL renderer with the player's kite where the chase camera holds it, the page's camera choice
// taken and its malformed messages dropped; and view_state places the hand as the host does.
#include "client/view/player_view.hpp"

#include <civetweb.h>
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <thread>
#include <vector>

#include "client/render/scene.hpp"
#include "client/view/view_feed.hpp"
#include "kenka/replay.hpp"
#include "tests/client/web/ws_page.hpp"
#include "tests/fixture.hpp"

namespace kenka::client {
namespace {

using namespace std::chrono_literals;
using Json = nlohmann::json;

MatchConfig two_players() {
  MatchConfig c;
  c.arena = load_arena(resolve_arena_path("pocket"));
  c.wind_spinup_s = 2.0;
  for (const char* name : {"alice", "bob"}) {
    PlayerConfig p;
    p.bot = "flier";
    p.name = name;
    p.line.length_m = 20.0;
    p.line.segments = 20;
    c.players.push_back(p);
  }
  return c;
}

// The newest state message that satisfies `pred` (null after 20 s without one).
template <class Pred>
Json state_of(test::Page& page, Pred pred) {
  Json found;
  page.wait([&](test::Page& p) {
    for (auto it = p.texts.rbegin(); it != p.texts.rend(); ++it) {
      Json j = Json::parse(*it, nullptr, false);
      if (!j.is_discarded() && pred(j)) {
        found = j;
        return true;
      }
    }
    return false;
  });
  return found;
}

int port_of(const std::string& url) {
  return std::stoi(url.substr(url.rfind(':') + 1));
}

TEST(PlayerView, ShowsTheWaitingRosterThenThePictureWithTheHudsFacts) {
  const MatchConfig c = two_players();
  Match m = make_match(c, test::aero());
  Inputs none;
  none.players.resize(2);
  for (int t = 0; t < 240; ++t) step(m.model, m.state, none, m.workspace);  // 2 s: both kites up a little
  PlayerViewSettings set;
  set.address = "127.0.0.1:0";
  set.width = 320;
  set.height = 180;
  set.fps = 20;
  PlayerView view(set, c, m.model, 0);
  test::Page page;
  ASSERT_TRUE(page.open(port_of(view.url())));
  ViewFacts f;
  f.phase = "waiting";
  f.waiting_for = 1;
  view.show(m.state, f);
  const Json waiting = state_of(page, [](const Json& j) { return j.value("phase", "") == "waiting"; });
  ASSERT_FALSE(waiting.is_null()) << "no waiting state";
  EXPECT_EQ(waiting["waiting_for"], 1);
  ASSERT_EQ(waiting["roster"].size(), 2u);
  EXPECT_EQ(waiting["roster"][0]["name"], "alice");
  EXPECT_EQ(waiting["roster"][0]["me"], true);
  EXPECT_EQ(waiting["roster"][1]["name"], "bob");
  {
    std::lock_guard<std::mutex> lock(page.mutex);
    EXPECT_TRUE(page.frames.empty()) << "a picture before the start";
  }
  f.phase = "running";
  f.tension_n = 12.5;
  f.breaking_n = 900.0;
  f.line_m = 20.0;
  f.reel = "out";
  f.events = {"0.0 s  start"};
  view.name_player(1, "bob the second");
  view.show(m.state, f);
  const Json running =
      state_of(page, [](const Json& j) { return j.value("phase", "") == "running" && j.contains("frame"); });
  ASSERT_FALSE(running.is_null()) << "no running state with a frame; trouble: " << view.trouble();
  EXPECT_EQ(running["camera"], "chase");
  EXPECT_DOUBLE_EQ(running["me"]["tension_n"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(running["me"]["breaking_n"].get<double>(), 900.0);
  EXPECT_EQ(running["me"]["reel"], "out");
  EXPECT_EQ(running["events"][0], "0.0 s  start");
  EXPECT_EQ(running["roster"][1]["name"], "bob the second");
  ASSERT_EQ(running["kites"].size(), 1u) << "a marker for the other kite, none for the player's own";
  EXPECT_EQ(running["kites"][0]["name"], "bob the second");
  EXPECT_EQ(running["kites"][0]["player"], 1);
  // The picture: a JPEG of the asked size, the 16-byte header before it.
  std::vector<unsigned char> frame;
  {
    std::unique_lock<std::mutex> lock(page.mutex);
    ASSERT_TRUE(page.got.wait_for(lock, 20s, [&] { return !page.frames.empty(); })) << "no picture";
    frame.assign(page.frames.back().begin() + 16, page.frames.back().end());
  }
  const cv::Mat img = cv::imdecode(frame, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << "not a JPEG";
  EXPECT_EQ(img.cols, 320);
  EXPECT_EQ(img.rows, 180);
  // The player's kite a third of the way down, at the centre: its washi's vermilion (player 0)
  // is near there, and nowhere in the bottom half (ground and the line's near end).
  const Vec3 red = render::player_colour(0);
  const auto reddish = [&](const cv::Vec3b& p) {
    const cv::Vec3d bgr(p[0], p[1], p[2]);
    return std::abs(bgr[2] - 255 * red.x()) < 60 && std::abs(bgr[1] - 255 * red.y()) < 60 &&
           std::abs(bgr[0] - 255 * red.z()) < 60;
  };
  int near_third = 0;
  for (int y = 60 - 25; y <= 60 + 25; ++y)
    for (int x = 160 - 40; x <= 160 + 40; ++x) near_third += reddish(img.at<cv::Vec3b>(y, x));
  EXPECT_GT(near_third, 3) << "the player's kite is not where the chase camera holds it";
  // The whole picture against a golden image: the chase camera and the players' colours (each
  // kite's washi and line in its player's colour). PSNR over 30 dB, as the renderer's golden.
  const std::string golden = std::string(KENKA_TEST_SOURCE_DIR) + "/client/view/golden/chase_two_players.png";
  if (std::getenv("KENKA_WRITE_GOLDEN")) {
    ASSERT_TRUE(cv::imwrite(golden, img));
  } else {
    const cv::Mat want = cv::imread(golden);
    ASSERT_FALSE(want.empty()) << "no golden image at " << golden << " (KENKA_WRITE_GOLDEN=1 makes it)";
    ASSERT_EQ(want.size(), img.size());
    EXPECT_GT(cv::PSNR(img, want), 30.0);
  }
  // The page's camera choice is taken; a malformed or unknown one is dropped and counted.
  page.send_text(R"({"camera":"eye"})");
  page.send_text("{\"camera\":");
  page.send_text(R"({"camera":"drone"})");
  page.send_text(R"({"camera":"orbit","hand":[1,2,3]})");
  for (int i = 0; i < 300 && view.stream_stats().messages_dropped < 3; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(view.camera(), render::CameraKind::Eye);
  EXPECT_EQ(view.stream_stats().messages_in, 1u);
  EXPECT_EQ(view.stream_stats().messages_dropped, 3u);
}

// --device browser: the first page's controls reach the device, a second page's do not, and
// the first page gone leaves the hand where it is with the reel stopped.
TEST(PlayerView, OnlyTheFirstPageControlsTheBrowserDevice) {
  const MatchConfig c = two_players();
  Match m = make_match(c, test::aero());
  PlayerViewSettings set;
  set.address = "127.0.0.1:0";
  set.width = 160;
  set.height = 90;
  BrowserDevice device;  // outlives the view, whose handlers may reach it until the view goes
  PlayerView view(set, c, m.model, 0);
  view.set_browser(&device);
  auto first = std::make_unique<test::Page>();
  ASSERT_TRUE(first->open(port_of(view.url())));
  for (int i = 0; i < 500 && view.stream_stats().viewers_now < 1; ++i) std::this_thread::sleep_for(10ms);
  test::Page second;
  ASSERT_TRUE(second.open(port_of(view.url())));
  for (int i = 0; i < 500 && view.stream_stats().viewers_now < 2; ++i) std::this_thread::sleep_for(10ms);
  first->send_text(R"({"stylus":[0.02,0.01,0.0],"buttons":1})");
  for (int i = 0; i < 500 && view.stream_stats().messages_in < 1; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_DOUBLE_EQ(device.reading().position_m.x(), 0.02);
  EXPECT_EQ(device.reading().buttons, 1u);
  second.send_text(R"({"stylus":[-0.02,0.0,0.0],"buttons":2})");
  for (int i = 0; i < 500 && view.stream_stats().messages_dropped < 1; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(view.stream_stats().messages_dropped, 1u) << "a watching page's control was taken";
  EXPECT_DOUBLE_EQ(device.reading().position_m.x(), 0.02);
  first.reset();
  for (int i = 0; i < 500 && device.reading().buttons != 0; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(device.reading().buttons, 0u) << "the reel goes on after the controlling page left";
  EXPECT_DOUBLE_EQ(device.reading().position_m.x(), 0.02) << "the hand moved when the page left";
  // The second page is the first now: it controls.
  second.send_text(R"({"stylus":[-0.02,0.0,0.0],"buttons":2})");
  for (int i = 0; i < 500 && view.stream_stats().messages_in < 2; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_DOUBLE_EQ(device.reading().position_m.x(), -0.02);
}

TEST(ViewState, PlacesTheHandWhereTheDeviceHasItNowAsTheHostWould) {
  const MatchConfig c = two_players();
  Match m = make_match(c, test::aero());
  WorldView world(config_to_text(c, "pocket"), test::aero());
  const Vec3 ws(0.05, -0.02, 0.1);
  const State s = view_state(world, 0, 0.0, ws);
  const PlayerModel& pm = world.model().ground_players.players[0];
  const Vec2 body = s.players[0].x;
  const Vec3 want =
      Vec3(body.x(), body.y(), world.model().ground.height_at(body.x(), body.y()) + pm.shoulder_height_m) +
      pm.workspace_scale * ws;
  EXPECT_LT((s.fliers[0].hand - want).norm(), 1e-12);
  EXPECT_LT((s.fliers[0].line.x.front() - want).norm(), 1e-12) << "the line's near end is not at the hand";
  EXPECT_TRUE(s.wind.u.empty()) << "the wind is not copied a frame";
}

}  // namespace
}  // namespace kenka::client
