// The player's own live view (issue #32): `kenka join` draws its player's world off-screen and
// serves it to a browser with the HUD beside it. The picture is the client's own copy of the
// world, not the spectator's delayed one: the player's kite as the freshest snapshot has it, the
// others interpolated as a spectator sees them, and the player's hand and the near end of their
// line where the device has them now, before the host confirms.
//
// Threads: show() is called from the play loop and only copies; the frames are drawn on the
// view's own thread (the EGL context lives there) and served on civetweb's, so neither the
// play loop nor a force device's 1 kHz servo waits for a picture.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "client/browser_device.hpp"
#include "client/render/camera.hpp"
#include "client/web/frame_server.hpp"
#include "kenka/match.hpp"

namespace kenka::client {

struct PlayerViewSettings {
  std::string address = "127.0.0.1:8090";  // --view; the next free port is taken where it is in use
  int width = 960, height = 540;           // --view-size
  double fps = 30.0;
  int jpeg_quality = 80;
};

// What the HUD says besides the picture, as the play loop knows it.
struct ViewFacts {
  std::string phase = "waiting";  // waiting, running, over
  int waiting_for = 0;            // free slots, before the start
  std::vector<bool> slot_free;    // by player: no one in that slot yet
  double clock_s = 0.0, left_s = -1.0;
  double tension_n = 0.0, breaking_n = 0.0, line_m = 0.0;
  std::string reel = "stop";     // out, in, stop
  Vec3 wind_m_s = Vec3::Zero();  // as the snapshots carry it: the host samples the field's middle, 10 m up
  double kite_height_m = 0.0;
  Vec3 workspace_m = Vec3::Zero();  // where the hand is drawn, in the workspace (the page times its keys by it)
  std::string touching;             // the other player whose line touches this one's, if any
  std::vector<std::string> events;  // the last few, newest last
  std::string result;               // after the end: the host's words
};

class PlayerView {
 public:
  // Opens the server (throws web::WebError: the address is bad or no port from it is free) and
  // starts the drawing thread for a match of `config` in which this client is `player`.
  PlayerView(const PlayerViewSettings& settings, const MatchConfig& config, const Model& model, int player);
  ~PlayerView();
  PlayerView(const PlayerView&) = delete;
  PlayerView& operator=(const PlayerView&) = delete;

  std::string url() const { return server_.url(); }
  // The world to draw next (a copy is kept) and what the HUD says.
  void show(const State& state, const ViewFacts& facts);
  // The device the first page's controls go to (--device browser); null: the page only watches.
  void set_browser(BrowserDevice* device);
  // A player's name, once the host has said it.
  void name_player(int player, const std::string& name);
  // The match's kites changed (a player joined with a kite of their own, a kite's picture came):
  // drawn from these from the next frame (copies are kept; the names stay).
  void set_match(const MatchConfig& config, const Model& model);
  // The camera the page chose (chase, eye, orbit); chase until it chooses.
  render::CameraKind camera() const { return camera_.load(); }
  // Whether a page is open now.
  bool watched() const { return server_.stats().viewers_now > 0; }
  // Why there is no picture ("" while there is one): the renderer could not start.
  std::string trouble() const;
  web::StreamStats stream_stats() const { return server_.stats(); }
  // The time each drawn frame took to render and to encode as JPEG (ms), in order.
  std::vector<double> draw_ms() const;
  std::vector<double> encode_ms() const;
  std::uint64_t frames_drawn() const { return frames_.load(); }

 private:
  bool on_message(const web::PageMessage& m);
  void draw_loop();
  PlayerViewSettings set_;
  MatchConfig config_;
  Model model_;
  int player_;
  web::FrameServer server_;
  std::atomic<render::CameraKind> camera_{render::CameraKind::Chase};
  std::atomic<BrowserDevice*> browser_{nullptr};
  std::atomic<std::uint64_t> frames_{0};
  mutable std::mutex mutex_;
  std::condition_variable fresh_;
  State state_;
  ViewFacts facts_;
  std::uint64_t version_ = 0;
  bool stop_ = false;
  std::unique_ptr<std::pair<MatchConfig, Model>> next_match_;  // set_match's, for the draw loop
  std::string trouble_;
  std::vector<double> draw_ms_, encode_ms_;
  std::thread thread_;
};

}  // namespace kenka::client
