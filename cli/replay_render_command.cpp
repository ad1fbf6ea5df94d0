// kenka replay render: a replay to a video, off-screen (issue #7).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/results_command.hpp"
#include "client/render/egl_context.hpp"
#include "client/render/replay_render.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/replay.hpp"
#include "kenka/scenario.hpp"

namespace kenka::cli {

namespace {

const char* kHelp =
    "usage: kenka replay render FILE --out VIDEO [options]\n"
    "\n"
    "Re-simulates the replay and draws it off-screen (OpenGL through EGL: Mesa's llvmpipe\n"
    "without a GPU) into a video: the arena, every kite with its washi and bent spars, the\n"
    "lines with their sag, the tails, the players, and a HUD with names, line tension, score\n"
    "and clock. Shows a progress bar and the time left on stderr.\n"
    "\n"
    "options:\n"
    "  --out VIDEO      .mp4 (H.264) or .avi (Motion JPEG); written whole or not at all\n"
    "  --camera KIND    orbit (default: about the fight), follow[:P] (behind player P's kite),\n"
    "                   eye[:P] (player P's eyes, looking up at the kite); P from 0\n"
    "  --size WxH       frame size (default 1280x720)\n"
    "  --fps N          frames per second of match time (default 30)\n"
    "  --from S, --to S the stretch of the match to render, seconds (default all)\n"
    "  --no-hud         without the text\n"
    "  --wind           show the wind: drifting streaks carried by the wind grid\n"
    "  --assets DIR     asset folder (default $KENKA_ASSETS or the source tree's assets/)\n"
    "\n"
    "Exit status: 0 written, 1 rendering or encoding failed, 2 bad arguments or a bad replay.\n";

}  // namespace

int replay_render_command(const std::vector<std::string>& argv) {
  if (!argv.empty() && (argv[0] == "--help" || argv[0] == "-h")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  std::vector<std::string> rest = argv;
  std::string path;
  if (!rest.empty() && rest[0].rfind("--", 0) != 0) {
    path = rest[0];
    rest.erase(rest.begin());
  }
  render::RenderSettings s;
  std::string out;
  std::string results_url;  // --results: where a match id finds its replay
  try {
    Args a(rest, {"out", "camera", "size", "fps", "from", "to", "assets", "results"}, {"no-hud", "wind", "help"});
    if (a.has("help")) {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (a.has("assets")) ::setenv("KENKA_ASSETS", a.str("assets", "").c_str(), 1);
    results_url = a.str("results", "");
    if (path.empty()) throw UsageError("which replay? (kenka replay render FILE --out VIDEO)");
    out = a.str("out", "");
    if (out.empty()) throw UsageError("render needs --out VIDEO (.mp4 or .avi)");
    check_video_path(out);
    std::string why;
    if (!render::parse_camera(a.str("camera", "orbit"), s.camera, why)) throw UsageError("--camera: " + why);
    read_frame_options(a, s.width, s.height, s.fps);
    s.from_s = a.num("from", 0.0);
    s.to_s = a.num("to", -1.0);
    if (s.from_s < 0.0 || (a.has("to") && !(s.to_s > s.from_s))) throw UsageError("--from and --to: 0 <= from < to");
    s.hud = !a.has("no-hud");
    s.wind = a.has("wind");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka replay render: %s\n", e.what());
    return 2;
  }
  try {
    const Replay r = read_replay(replay_path_of(path, results_url));
    const AeroTable aero = AeroTable::load(asset_dir() + "/aero/flat_kite.aero");
    const bool tty = ::isatty(2);
    const auto t0 = std::chrono::steady_clock::now();
    int last_decile = -1;
    const auto progress = [&](const render::RenderProgress& p) {
      const double done = static_cast<double>(p.frame) / std::max<long>(1, p.frames);
      const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double left = done > 0 ? spent * (1 - done) / done : 0.0;
      const int decile = static_cast<int>(done * 10);
      if (!tty && decile == last_decile && p.frame != p.frames) return;
      last_decile = decile;
      char bar[31];
      const int n = static_cast<int>(done * 30);
      for (int i = 0; i < 30; ++i) bar[i] = i < n ? '#' : '.';
      bar[30] = 0;
      std::fprintf(stderr, "%s[%s] %3.0f%%  frame %ld of %ld, %.1f s of match, %.1f frames/s, %.0f s left%s",
                   tty ? "\r" : "", bar, 100 * done, p.frame, p.frames, p.match_s, p.frame / std::max(spent, 1e-9),
                   left, tty ? "" : "\n");
      std::fflush(stderr);
    };
    const render::RenderResult res = render::render_replay(r, aero, out, s, progress);
    if (tty) std::fputc('\n', stderr);
    std::printf(
        "wrote %s: %ld frames, %dx%d at %.0f fps, %s; per frame: draw %.1f ms, encode %.1f ms, "
        "simulate %.1f ms (%s)\n",
        out.c_str(), res.frames, s.width, s.height, s.fps, res.codec.c_str(), res.render_ms_per_frame,
        res.encode_ms_per_frame, res.simulate_ms_per_frame, res.renderer.c_str());
    if (res.sail_pictures > 0)
      std::printf("  %d sail picture%s the replay carries drawn on the kites\n", res.sail_pictures,
                  res.sail_pictures == 1 ? "" : "s");
    return 0;
  } catch (const ReplayError& e) {
    std::fprintf(stderr, "kenka replay render: %s\n", e.what());
    return 2;
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "kenka replay render: %s\n", e.what());
    return 1;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka replay render: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {  // the replay's config, refused by the match
    std::fprintf(stderr, "kenka replay render: %s\n", e.what());
    return 2;
  }
}

}  // namespace kenka::cli
