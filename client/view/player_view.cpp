#include "client/view/player_view.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "client/render/renderer.hpp"
#include "client/render/scene.hpp"
#include "client/render/video_out.hpp"
#include "client/view/player_page.hpp"
#include "kenka/haptics/input_devices.hpp"

namespace kenka::client {

namespace {

using Json = nlohmann::ordered_json;

web::FrameServerOptions server_options(const PlayerViewSettings& s) {
  web::FrameServerOptions o;
  o.address = s.address;
  o.flag = "--view";
  o.title = "kenka: your view";
  o.page_html = player_page_html();
  o.free_port_tries = 20;
  o.max_message_bytes = 256;
  return o;
}

std::string css_colour(int player) {
  const Vec3 c = render::player_colour(player);
  char b[32];
  std::snprintf(b, sizeof b, "rgb(%d,%d,%d)", static_cast<int>(255 * c.x()), static_cast<int>(255 * c.y()),
                static_cast<int>(255 * c.z()));
  return b;
}

const char* camera_name(render::CameraKind k) {
  switch (k) {
    case render::CameraKind::Eye:
      return "eye";
    case render::CameraKind::Orbit:
      return "orbit";
    default:
      return "chase";
  }
}

// Where another kite is in the frame, or, out of it, the point of the frame's edge towards it,
// as fractions of the width and height (x right, y down).
Json marker(const render::Camera& cam, double aspect, const Vec3& world) {
  const Eigen::Vector4d v = cam.view() * Eigen::Vector4d(world.x(), world.y(), world.z(), 1.0);
  const double t = std::tan(0.5 * cam.fov_y_deg * kPi / 180.0);
  Json j;
  if (v.z() < -cam.near_m) {
    const double x = v.x() / (-v.z() * t * aspect), y = v.y() / (-v.z() * t);  // -1..1 inside
    if (std::abs(x) <= 1.0 && std::abs(y) <= 1.0) {
      j["x"] = 0.5 + 0.5 * x;
      j["y"] = 0.5 - 0.5 * y;
      j["in_view"] = true;
      return j;
    }
  }
  // Out of the frame (or behind the camera): the direction from the centre, on the view plane.
  double dx = v.x() / aspect, dy = v.y();
  const double n = std::max(1e-9, std::max(std::abs(dx), std::abs(dy)));
  dx /= n, dy /= n;  // onto the square's edge
  j["x"] = 0.5 + 0.47 * dx;
  j["y"] = 0.5 - 0.47 * dy;
  j["in_view"] = false;
  j["angle_deg"] = std::atan2(-dy, dx) * 180.0 / kPi;
  return j;
}

}  // namespace

PlayerView::PlayerView(const PlayerViewSettings& settings, const MatchConfig& config, const Model& model, int player)
    : set_(settings), config_(config), model_(model), player_(player), server_(server_options(settings)) {
  server_.on_message([this](const web::PageMessage& m) { return on_message(m); });
  // The controlling page gone: the hand stays where it is, the reel stops.
  server_.on_close([this](int, bool was_first) {
    if (BrowserDevice* b = browser_.load(); b && was_first) b->page_gone();
  });
  thread_ = std::thread([this] { draw_loop(); });
}

PlayerView::~PlayerView() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  fresh_.notify_all();
  thread_.join();
}

std::string PlayerView::trouble() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return trouble_;
}

std::vector<double> PlayerView::draw_ms() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return draw_ms_;
}

std::vector<double> PlayerView::encode_ms() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return encode_ms_;
}

void PlayerView::show(const State& state, const ViewFacts& facts) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = state;
    facts_ = facts;
    ++version_;
  }
  fresh_.notify_all();
}

void PlayerView::name_player(int player, const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (player >= 0 && player < static_cast<int>(config_.players.size()) && !name.empty())
    config_.players[player].name = name;
}

void PlayerView::set_match(const MatchConfig& config, const Model& model) {
  std::lock_guard<std::mutex> lock(mutex_);
  next_match_ = std::make_unique<std::pair<MatchConfig, Model>>(config, model);
  for (std::size_t i = 0; i < config.players.size() && i < config_.players.size(); ++i)
    if (!config_.players[i].name.empty()) next_match_->first.players[i].name = config_.players[i].name;
}

void PlayerView::set_browser(BrowserDevice* device) {
  browser_.store(device);
}

// The page's messages are untrusted: one small JSON object from the first page, the browser
// device's controls (parse_browser_control says what they must be) or {"camera": "chase"|"eye"|
// "orbit"}; anything else is dropped (and counted by the server).
bool PlayerView::on_message(const web::PageMessage& m) {
  if (!m.first) return false;
  if (m.text.find("\"stylus\"") != std::string_view::npos) {
    BrowserDevice* b = browser_.load();
    return b && b->take(m.text);
  }
  const Json j = Json::parse(m.text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.size() != 1 || !j.contains("camera") || !j["camera"].is_string())
    return false;
  const std::string c = j["camera"].get<std::string>();
  if (c == "chase")
    camera_.store(render::CameraKind::Chase);
  else if (c == "eye")
    camera_.store(render::CameraKind::Eye);
  else if (c == "orbit")
    camera_.store(render::CameraKind::Orbit);
  else
    return false;
  return true;
}

void PlayerView::draw_loop() {
  std::unique_ptr<render::Renderer> renderer;
  std::vector<KiteDesign> designs;
  try {
    renderer = std::make_unique<render::Renderer>(set_.width, set_.height);
    designs = render::designs_of(config_);
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    trouble_ = e.what();
  }
  bool arena_set = false;
  const double aspect = static_cast<double>(set_.width) / set_.height;
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / std::max(1.0, set_.fps)));
  auto next = std::chrono::steady_clock::now();
  std::uint64_t seen = 0;
  State state;
  ViewFacts facts;
  MatchConfig names;  // the config as last named (the arena is drawn from config_, which stays)
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      fresh_.wait_until(lock, next, [&] { return stop_; });
      if (stop_) return;
      if (version_ != seen) {
        state = state_;
        facts = facts_;
        seen = version_;
      }
      if (next_match_) {
        // Only this thread reads the config and model outside the lock: replaced here, under it.
        config_ = std::move(next_match_->first);
        model_ = std::move(next_match_->second);
        next_match_.reset();
        try {
          designs = render::designs_of(config_);
        } catch (const std::exception& e) {
          trouble_ = e.what();
        }
        arena_set = false;
      }
      names.players = config_.players;
    }
    next += period;
    const auto now = std::chrono::steady_clock::now();
    if (now > next + period) next = now;  // far behind (a slow machine): do not race to catch up
    Json j;
    j["phase"] = facts.phase;
    j["player"] = player_;
    j["camera"] = camera_name(camera_.load());
    j["waiting_for"] = facts.waiting_for;
    j["clock_s"] = facts.clock_s;
    j["left_s"] = facts.left_s;
    Json me;
    me["tension_n"] = facts.tension_n;
    me["breaking_n"] = facts.breaking_n;
    me["line_m"] = facts.line_m;
    me["reel"] = facts.reel;
    me["wind_m_s"] = facts.wind_m_s.head<2>().norm();
    me["wind_dir_deg"] = std::atan2(facts.wind_m_s.y(), facts.wind_m_s.x()) * 180.0 / kPi;
    me["height_m"] = facts.kite_height_m;
    me["workspace_m"] = {facts.workspace_m.x(), facts.workspace_m.y(), facts.workspace_m.z()};
    me["touching"] = facts.touching;
    j["me"] = me;
    Json roster = Json::array();
    for (std::size_t i = 0; i < names.players.size(); ++i) {
      const double score = i < state.progress.score.size() ? state.progress.score[i] : 0.0;
      const bool cut = i < state.fliers.size() && state.fliers[i].line_cut;
      roster.push_back(Json{{"name", names.players[i].name},
                            {"colour", css_colour(static_cast<int>(i))},
                            {"score", score},
                            {"cut", cut},
                            {"me", static_cast<int>(i) == player_},
                            {"free", i < facts.slot_free.size() && facts.slot_free[i]}});
    }
    j["roster"] = roster;
    j["events"] = facts.events;
    j["result"] = facts.result;
    j["trouble"] = renderer ? "" : "no picture: " + trouble();
    j["browser_device"] = browser_.load() != nullptr;
    const Vec3 half = haptics::no_force_limits().workspace_half_m;
    j["workspace_half_m"] = {half.x(), half.y(), half.z()};
    // Drawn only while a page watches: a frame costs a CPU renderer 10-20 ms, which a player
    // without a browser open (and the machine's other work) should not pay.
    const bool drawable = renderer && server_.stats().viewers_now > 0 && facts.phase != "waiting" &&
                          state.fliers.size() == config_.players.size() && !state.fliers.empty();
    Json kites = Json::array();
    if (drawable) {
      try {
        render::SceneSource src;
        src.config = &config_;
        src.model = &model_;
        src.state = &state;
        src.designs = designs;
        if (!arena_set) renderer->set_arena(src), arena_set = true;
        render::CameraChoice choice;
        choice.kind = camera_.load();
        choice.player = player_;
        const render::Camera cam = render::place_camera(choice, state, facts.clock_s, aspect);
        render::Hud hud;
        hud.show = false;  // the page draws the HUD, sharper as HTML
        const auto t0 = std::chrono::steady_clock::now();
        const cv::Mat frame = renderer->render(src, cam, hud);
        const auto t1 = std::chrono::steady_clock::now();
        for (int i = 0; i < static_cast<int>(state.fliers.size()); ++i) {
          if (i == player_) continue;
          Json k = marker(cam, aspect, state.fliers[i].kite.x);
          k["player"] = i;
          k["name"] = i < static_cast<int>(names.players.size()) ? names.players[i].name : "";
          k["colour"] = css_colour(i);
          k["cut"] = state.fliers[i].line_cut;
          kites.push_back(k);
        }
        j["kites"] = kites;
        j["frame"] = frames_.load() + 1;  // the picture that follows this state
        server_.publish_state(j.dump(-1, ' ', false, Json::error_handler_t::replace));
        std::vector<unsigned char> jpeg = render::jpeg(frame, set_.jpeg_quality);
        const auto t2 = std::chrono::steady_clock::now();
        server_.publish(std::move(jpeg));
        frames_.fetch_add(1);
        std::lock_guard<std::mutex> lock(mutex_);
        draw_ms_.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        encode_ms_.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        trouble_ = e.what();
        renderer.reset();
      }
    }
    if (!drawable || !renderer) {
      j["kites"] = kites;
      server_.publish_state(j.dump(-1, ' ', false, Json::error_handler_t::replace));
    }
  }
}

}  // namespace kenka::client
