#include "client/render/replay_render.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "client/render/renderer.hpp"
#include "client/render/video_out.hpp"
#include "client/render/wind_streaks.hpp"

namespace kenka::render {

RenderResult render_replay(const Replay& replay, const AeroTable& aero, const std::string& out_path,
                           const RenderSettings& s, const std::function<void(const RenderProgress&)>& progress) {
  using Clock = std::chrono::steady_clock;
  std::string arena_ref;
  const double dt = config_from_text(replay.config_text, "replay config", arena_ref).dt_s;
  // In seconds before any cast: --from 1e20 is no tick (its cast wrapped and rendered it all).
  const double length_s = static_cast<double>(replay.ticks) * dt;
  if (!(s.from_s < length_s)) {
    char why[160];
    std::snprintf(why, sizeof why, "nothing to render: --from %g s is at or past the replay's end (%.2f s)", s.from_s,
                  length_s);
    throw std::invalid_argument(why);
  }
  const auto end_tick =
      static_cast<std::uint64_t>(s.to_s >= 0 ? std::min<double>(replay.ticks, std::floor(s.to_s / dt)) : replay.ticks);
  const auto start_tick = static_cast<std::uint64_t>(std::max(0.0, std::floor(s.from_s / dt)));
  if (start_tick >= end_tick) throw std::invalid_argument("nothing to render: --to is at or before --from");
  // The match from the keyframe before --from, its inputs read from the file as it plays on.
  ReplayPlayer player(replay, aero, start_tick);
  Match& m = player.match();
  Renderer renderer(s.width, s.height);
  SceneSource src;
  src.config = &m.config;
  src.model = &m.model;
  src.state = &m.state;
  src.designs = designs_of(m.config);
  renderer.set_arena(src);
  // The air over the fight: the arena's box (or round the fliers), up to 80 m.
  Vec3 lo(-60, -60, 1), hi(120, 60, 80);
  if (m.config.arena.size_m.x() > 0) {
    lo = Vec3(0, 0, 1);
    hi = Vec3(m.config.arena.size_m.x(), m.config.arena.size_m.y(), std::min(80.0, m.config.arena.size_m.z()));
  }
  WindStreaks streaks(lo, hi, 600, m.config.seed);
  std::vector<std::pair<Vec3, Vec3>> streak_lines;
  if (s.wind) src.wind_streaks = &streak_lines;
  VideoOut video(out_path, s.fps, cv::Size(s.width, s.height));
  RenderResult result;
  result.codec = video.codec();
  result.renderer = renderer.description();
  RenderProgress p;
  p.frames = static_cast<long>(std::floor((end_tick - start_tick) * dt * s.fps)) + 1;
  double render_s = 0, encode_s = 0, sim_s = 0;
  double next_frame_s = start_tick * dt;
  while (true) {
    const double t = m.state.tick * dt;
    if (t + 1e-9 >= next_frame_s) {
      const auto t0 = Clock::now();
      if (s.wind) {
        streaks.advance(m.model, m.state, 1.0 / s.fps);
        streak_lines = streaks.streaks();
      }
      Hud hud = hud_of(&m.config, m.state, t, dt);
      hud.show = s.hud;
      const cv::Mat frame = renderer.render(src, place_camera(s.camera, m.state, t), hud);
      const auto t1 = Clock::now();
      video.write(frame);
      const auto t2 = Clock::now();
      render_s += std::chrono::duration<double>(t1 - t0).count();
      encode_s += std::chrono::duration<double>(t2 - t1).count();
      ++p.frame;
      p.match_s = t;
      if (progress) progress(p);
      next_frame_s += 1.0 / s.fps;
      if (p.frame >= p.frames) break;
    }
    if (m.state.tick >= end_tick) break;
    const auto t0 = Clock::now();
    if (!player.step()) break;
    sim_s += std::chrono::duration<double>(Clock::now() - t0).count();
  }
  video.close();
  result.frames = video.frames();
  if (result.frames > 0) {
    result.render_ms_per_frame = 1e3 * render_s / result.frames;
    result.encode_ms_per_frame = 1e3 * encode_s / result.frames;
    result.simulate_ms_per_frame = 1e3 * sim_s / result.frames;
  }
  result.sail_pictures = renderer.sail_pictures();
  return result;
}

}  // namespace kenka::render
