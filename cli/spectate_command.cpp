// kenka spectate: joins a hosted match as a spectator (no player) and renders it off-screen, to
// a live MJPEG stream for browsers and/or a video file (issue #7).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/json_out.hpp"
#include "cli/trust_options.hpp"
#include "client/match_client.hpp"
#include "client/play_loop.hpp"
#include "client/render/renderer.hpp"
#include "client/render/video_out.hpp"
#include "client/web/frame_server.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/percentile.hpp"
#include "kenka/replay.hpp"
#include "kenka/scenario.hpp"
#include "protocol/dds_util.hpp"

namespace kenka::cli {

namespace {

const char* kHelp =
    "usage: kenka spectate [options]\n"
    "\n"
    "Joins a match hosted by `kenka host` as a spectator (it takes no player's slot) and draws it\n"
    "off-screen (OpenGL through EGL), at --fps frames a second: served live to browsers at\n"
    "--http (a page at /, the Motion JPEG stream at /stream.mjpg, the newest frame at\n"
    "/frame.jpg) and/or written to a video (--out). Kites are drawn where the host's snapshots,\n"
    "interpolated, put them. A viewer too slow for the stream misses frames, never slows it.\n"
    "Ends with the match, when the host goes, after --seconds, or on Ctrl-C, with a summary\n"
    "(with --json, one JSON object).\n"
    "\n"
    "options:\n"
    "  --match ID       the match to watch (default: the only one announced)\n"
    "  --http HOST:PORT serve the stream there (e.g. 127.0.0.1:8080; port 0: any free one)\n"
    "  --out VIDEO      also record it, .mp4 (H.264) or .avi (Motion JPEG)\n"
    "  --camera KIND    orbit (default), follow[:P], eye[:P]\n"
    "  --size WxH       frame size (default 1280x720)\n"
    "  --fps N          frames a second (default 30)\n"
    "  --quality Q      JPEG quality of the stream, 10 to 100 (default 80)\n"
    "  --seconds S      leave after S seconds (default: stay to the end)\n"
    "  --domain ID      DDS domain, 0..230 (default 0)\n"
    "  --timeout S      how long to look for the match (default 10)\n"
    "  --host-key FP    watch only the host whose key has this fingerprint\n"
    "  --secure FOLDER  secure mode: the identity folder (kenka certs issue --role spectator)\n"
    "  --json           the summary as one JSON object\n"
    "  --assets DIR     asset folder (must match the host's)\n"
    "\n"
    "Exit status: 0 watched to the end (or left), 1 no match, or rendering or the address\n"
    "failed, 2 bad arguments, 3 the host went away.\n";

std::atomic<bool> g_stop{false};
extern "C" void on_spectate_signal(int) {
  g_stop.store(true);
}

}  // namespace

int spectate_command(const std::vector<std::string>& argv) {
  client::ClientSettings cs;
  cs.kind = "spectator";
  cs.name = "spectator";
  std::string http, out;
  render::CameraChoice camera;
  std::string a_camera;  // as given, for errors
  int width = 1280, height = 720, quality = 80;
  double fps = 30.0, seconds = 0.0;
  bool json = false;
  try {
    Args a(argv,
           {"match", "http", "out", "camera", "size", "fps", "quality", "seconds", "domain", "timeout", "assets",
            "host-key", "secure"},
           {"json", "help"});
    if (a.has("help")) {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (a.has("assets")) ::setenv("KENKA_ASSETS", a.str("assets", "").c_str(), 1);
    cs.match_id = a.str("match", "");
    cs.domain = static_cast<int>(a.integer_in("domain", 0, 0, 230));
    cs.find_timeout_s = a.num("timeout", 10.0);
    if (!(cs.find_timeout_s > 0.0 && cs.find_timeout_s <= 600.0)) throw UsageError("--timeout must be in (0, 600] s");
    read_trust_options(a, cs);
    http = a.str("http", "");
    out = a.str("out", "");
    if (http.empty() && out.empty()) throw UsageError("nothing to do: give --http HOST:PORT, --out VIDEO or both");
    if (!out.empty()) check_video_path(out);
    std::string why;
    a_camera = a.str("camera", "orbit");
    if (!render::parse_camera(a_camera, camera, why)) throw UsageError("--camera: " + why);
    read_frame_options(a, width, height, fps);
    quality = static_cast<int>(a.integer_in("quality", 80, 10, 100));
    seconds = a.num("seconds", 0.0);
    if (seconds < 0.0) throw UsageError("--seconds must be positive");
    json = a.has("json");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka spectate: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, on_spectate_signal);
  std::signal(SIGTERM, on_spectate_signal);
  using Clock = std::chrono::steady_clock;
  try {
    // The address first: one in use is said before the match is looked for.
    std::unique_ptr<web::FrameServer> server;
    if (!http.empty()) {
      web::FrameServerOptions o;
      o.address = http;
      o.title = "kenka: a kite fight, live";
      server = std::make_unique<web::FrameServer>(o);
    }
    net::use_loopback_config_unless_set();
    const AeroTable aero = AeroTable::load(asset_dir() + "/aero/flat_kite.aero");
    client::MatchClient client(cs, aero);
    client.join();
    // A camera on a player the match does not have would silently show another one.
    if (camera.kind != render::CameraKind::Orbit && camera.player >= client.world().players()) {
      std::fprintf(stderr,
                   "kenka spectate: --camera %s: match %s has %d players, numbered 0 to %d as the host's log "
                   "numbers them\n",
                   a_camera.c_str(), client.match_id().c_str(), client.world().players(), client.world().players() - 1);
      return 2;
    }
    render::Renderer renderer(width, height);
    client::WorldView& world = client.world();
    State shown = world.state();
    render::SceneSource src;
    src.config = &world.config();
    src.model = &world.model();
    src.state = &shown;
    src.designs = render::designs_of(world.config());
    renderer.set_arena(src);
    std::unique_ptr<render::VideoOut> video;
    if (!out.empty()) video = std::make_unique<render::VideoOut>(out, fps, cv::Size(width, height));
    if (!json) {
      std::printf("watching match %s (%s)%s%s; host key %s\n", client.match_id().c_str(),
                  renderer.description().c_str(), server ? "; streaming at " : "", server ? server->url().c_str() : "",
                  client.host_key().c_str());
      std::fflush(stdout);
    }
    const auto t0 = Clock::now();
    auto next = t0;
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps));
    std::uint64_t frames = 0, late = 0;
    Clock::time_point first_frame_at{}, last_frame_at{};
    std::vector<double> draw_ms, encode_ms, age_ms;
    std::string why = "stopped";
    Clock::time_point snapshot_at = Clock::now();
    std::uint64_t snapshots_seen = 0;
    std::uint64_t generation = client.world_generation();
    for (;;) {
      if (g_stop.load()) break;
      if (!client.poll()) {
        why = client.why_over();
        break;
      }
      if (client.world_generation() != generation) {
        // A player's own kite, or a kite's picture, came: the designs and the sails again.
        generation = client.world_generation();
        src.designs = render::designs_of(world.config());
        shown = world.state();
      }
      client.take_events();
      if (world.snapshots() != snapshots_seen) {
        snapshots_seen = world.snapshots();
        snapshot_at = Clock::now();
      }
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      if (seconds > 0.0 && elapsed > seconds) {
        why = "left after " + std::to_string(static_cast<int>(seconds)) + " s";
        break;
      }
      if (Clock::now() >= next) {
        if (world.has_snapshot()) {
          // The world as the snapshots have it, the kites interpolated to one snapshot interval
          // behind the host's clock (smooth, as the player clients show them).
          shown = world.state();
          const double tick = client.display_tick();
          for (int i = 0; i < world.players(); ++i) {
            const net::KiteView k = world.kite_at(i, tick);
            shown.fliers[i].kite.x = k.kite;
            shown.fliers[i].kite.q = k.attitude;
          }
          const double t = shown.tick * world.model().dt_s;
          const auto a = Clock::now();
          render::Hud hud = render::hud_of(&world.config(), shown, t, world.model().dt_s);
          hud.title = "match " + client.match_id();
          for (int i = 0; i < world.players() && i < static_cast<int>(hud.players.size()); ++i)
            hud.players[i].tension_n = world.kite_at(i, tick).tension_n;
          const cv::Mat frame = renderer.render(src, render::place_camera(camera, shown, t), hud);
          const auto b = Clock::now();
          if (server) server->publish(render::jpeg(frame, quality));
          if (video) video->write(frame);
          const auto c = Clock::now();
          draw_ms.push_back(std::chrono::duration<double, std::milli>(b - a).count());
          encode_ms.push_back(std::chrono::duration<double, std::milli>(c - b).count());
          age_ms.push_back(std::chrono::duration<double, std::milli>(c - snapshot_at).count());
          if (frames == 0) first_frame_at = c;
          last_frame_at = c;
          ++frames;
        }
        next += period;
        // A frame late by less than a period is caught up with the next one; more than a period
        // behind, the frames missed are skipped (counted) rather than drawn in a burst.
        if (Clock::now() > next + period) {
          ++late;
          next = Clock::now() + period;
        }
      }
      const double until_next = std::chrono::duration<double>(next - Clock::now()).count();
      client.wait(std::max(0.0, std::min(until_next, 0.02)));
    }
    if (video) video->close();
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    const web::StreamStats st = server ? server->stats() : web::StreamStats{};
    // The rate from the first frame to the last (not counting the wait for the first snapshot).
    const double span_s = std::chrono::duration<double>(last_frame_at - first_frame_at).count();
    const double fps_got = frames > 1 && span_s > 0 ? (frames - 1) / span_s : 0.0;
    if (json) {
      Json j;
      j["match"] = client.match_id();
      j["why_over"] = why;
      j["seconds"] = secs;
      j["frames"] = static_cast<std::uint64_t>(frames);
      j["fps"] = fps_got;
      j["late_frames"] = static_cast<std::uint64_t>(late);
      j["draw_p50_ms"] = percentile(draw_ms, 0.5);
      j["draw_p99_ms"] = percentile(draw_ms, 0.99);
      j["encode_p50_ms"] = percentile(encode_ms, 0.5);
      j["snapshot_to_frame_p50_ms"] = percentile(age_ms, 0.5);
      j["snapshot_to_frame_p99_ms"] = percentile(age_ms, 0.99);
      j["stream"] = Json{{"published", static_cast<std::uint64_t>(st.frames_published)},
                         {"sent", static_cast<std::uint64_t>(st.frames_sent)},
                         {"skipped", static_cast<std::uint64_t>(st.frames_skipped)},
                         {"viewers", static_cast<std::uint64_t>(st.viewers_total)},
                         {"dropped", static_cast<std::uint64_t>(st.viewers_dropped)}};
      j["video"] = out;
      j["pictures"] =
          Json{{"received", client.pictures()}, {"bytes", client.picture_bytes()}, {"drawn", renderer.sail_pictures()}};
      j["host_key"] = client.host_key();
      j["host_gone"] = client.host_gone();
      j["dropped"] = Json{{"foreign", client.dropped().foreign},
                          {"forged", client.dropped().forged},
                          {"rival_announcements", client.dropped().rival_announcements}};
      print_json(j);
    } else {
      std::printf(
          "spectate: %s after %.1f s; %llu frames (%.1f a second, %llu late), draw %.1f ms and encode %.1f ms a "
          "frame (p50), snapshot to frame %.1f ms p50; stream: %llu frames to %llu viewers, %llu skipped for slow "
          "ones, %llu dropped%s%s\n",
          why.c_str(), secs, static_cast<unsigned long long>(frames), fps_got, static_cast<unsigned long long>(late),
          percentile(draw_ms, 0.5), percentile(encode_ms, 0.5), percentile(age_ms, 0.5),
          static_cast<unsigned long long>(st.frames_sent), static_cast<unsigned long long>(st.viewers_total),
          static_cast<unsigned long long>(st.frames_skipped), static_cast<unsigned long long>(st.viewers_dropped),
          out.empty() ? "" : "; video ", out.c_str());
    }
    if (client.host_gone()) {
      std::fprintf(stderr, "kenka spectate: %s\n", client.why_over().c_str());
      return 3;
    }
    return 0;
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "kenka spectate: %s\n", e.what());
    return 1;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka spectate: %s\n", e.what());
    return 1;
  } catch (const ReplayError& e) {
    std::fprintf(stderr, "kenka spectate: the host's match config: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka spectate: %s\n", e.what());
    return 1;
  }
}

}  // namespace kenka::cli
