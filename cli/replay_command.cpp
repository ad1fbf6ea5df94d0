// kenka replay: what a replay holds, whether it still plays the same, and the match at a tick.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/json_out.hpp"
#include "cli/results_command.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/design_rules.hpp"
#include "kenka/replay.hpp"

namespace kenka::cli {

namespace {

const char* kHelp =
    "usage: kenka replay info FILE\n"
    "       kenka replay verify FILE\n"
    "       kenka replay seek FILE --tick N [--json]\n"
    "       kenka replay render FILE --out VIDEO [--camera KIND] [--size WxH] [--fps N]\n"
    "\n"
    "info: the replay's build, config, length and chunks, then its events (the cuts, the kites\n"
    "  down, the contacts counted) and its result, from the match played again from its inputs\n"
    "  (about a tenth of the match's length; --structure: the structure alone, at once).\n"
    "verify: re-simulates the match from its config and inputs and compares every stored state\n"
    "  hash and every keyframe (the whole state, byte for byte); prints the first tick that\n"
    "  differs, if any (a different build is named: its physics may differ). A replay with no\n"
    "  hash, or more than 10 s without one, is not verified: it says which stretch.\n"
    "seek: the match at tick N, from the nearest keyframe before it: kites, players, score,\n"
    "  the pull on each hand,\n"
    "  and the state hash (checked against the replay's where it has one).\n"
    "render: draws the match off-screen (EGL) to a video, .mp4 (H.264) or .avi (Motion JPEG),\n"
    "  with a progress bar and the time left (kenka replay render --help).\n"
    "\n"
    "options:\n"
    "  --tick N           for seek (a tick is 1/120 s)\n"
    "  --json             for seek: one JSON object\n"
    "  --structure        for info: only the file's structure, without playing the match\n"
    "  --assets DIR       asset folder (default $KENKA_ASSETS or the source tree's assets/)\n"
    "  --results STORE    FILE may be a match's id as `kenka results` lists it: its replay, from\n"
    "                     this results store (default $XDG_DATA_HOME/kenka/results.sqlite)\n"
    "\n"
    "Exit status: 0 fine (verify: verified throughout), 1 verify found a divergence (seek: the\n"
    "state differs from the stored hash), 2 bad arguments or a malformed, truncated or\n"
    "mismatched replay (the error names the byte offset), 3 verify: no divergence where it\n"
    "could check, but a stretch of the match carries no hash (not verified).\n";

// The match's events and its result: the replay keeps the inputs, not what they led to, so
// the match is played again from them (at about 10x real time on one core: a line of progress
// where a person watches). Contacts, of which a fight has many, are counted, not listed.
void print_events_and_result(const Replay& r) {
  std::string arena;
  const MatchConfig config = config_from_text(r.config_text, "the replay's config", arena);
  const AeroTable aero = AeroTable::load(asset_dir() + "/aero/flat_kite.aero");
  ReplayPlayer player(r, aero, 0);
  const auto name = [&](int i) {
    return i >= 0 && i < static_cast<int>(config.players.size()) ? config.players[i].name : "?";
  };
  const bool tty = ::isatty(2);
  const double dt = player.match().model.dt_s;
  std::printf("  events     (the match played again from its inputs)\n");
  std::uint64_t contacts = 0;
  double first_contact_s = -1.0;
  while (player.step()) {
    const std::uint64_t tick = player.match().state.tick;
    if (tty && tick % 1200 == 0)
      std::fprintf(stderr, "\r\033[Kplaying the match again: %.0f of %.0f s", tick * dt, r.ticks * dt);
    for (const MatchEvent& e : player.report().events) {
      const double t = e.tick * dt;
      switch (e.kind) {
        case EventKind::Contact:
          if (contacts++ == 0) first_contact_s = t;
          break;
        case EventKind::Cut:
          if (e.other >= 0)
            std::printf("    %8.2f s  cut: %s's line cut by %s, at %.1f m\n", t, name(e.player).c_str(),
                        name(e.other).c_str(), e.height_m);
          else  // no line wore it through: its own pull broke it
            std::printf("    %8.2f s  cut: %s's line broke under its own pull, at %.1f m\n", t, name(e.player).c_str(),
                        e.height_m);
          break;
        case EventKind::KiteDown:
          std::printf("    %8.2f s  down: %s's kite\n", t, name(e.player).c_str());
          break;
        default:
          std::printf("    %8.2f s  %s\n", t, event_name(e.kind));
      }
    }
  }
  if (tty) std::fputs("\r\033[K", stderr);
  if (contacts > 0)
    std::printf("    contacts   %" PRIu64 " between lines, the first at %.2f s\n", contacts, first_contact_s);
  const State& st = player.match().state;
  std::vector<double> points(config.players.size(), 0.0);
  for (std::size_t i = 0; i < points.size() && i < st.progress.score.size(); ++i) points[i] = st.progress.score[i];
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return points[a] > points[b]; });
  std::printf("  result     %s after %.2f s, state hash %016" PRIx64 "\n",
              st.progress.over ? "the match's end" : "no end (it was stopped)", st.tick * dt, state_hash(st));
  int place = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k == 0 || points[order[k]] != points[order[k - 1]]) place = static_cast<int>(k) + 1;
    const PlayerConfig& p = config.players[order[k]];
    const bool down = order[k] < st.progress.down.size() && st.progress.down[order[k]];
    std::printf("    %2d. %-20s %6.1f points%s%s\n", place, p.name.c_str(), points[order[k]],
                p.bot.empty() ? "" : (" (" + p.bot + " bot)").c_str(), down ? ", kite down" : "");
  }
}

}  // namespace

int replay_command(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
    std::fputs(kHelp, argv.empty() ? stderr : stdout);
    return argv.empty() ? 2 : 0;
  }
  const std::string action = argv[0];
  if (action == "render") return replay_render_command(std::vector<std::string>(argv.begin() + 1, argv.end()));
  if (action != "info" && action != "verify" && action != "seek") {
    std::fprintf(stderr, "kenka replay: unknown action '%s' (info, verify, seek, render)\n", action.c_str());
    return 2;
  }
  std::vector<std::string> rest(argv.begin() + 1, argv.end());
  std::string path;
  if (!rest.empty() && rest[0].rfind("--", 0) != 0) {
    path = rest[0];
    rest.erase(rest.begin());
  }
  long long tick = 0;
  bool json = false;
  std::string results_url;  // --results: where a match id finds its replay
  bool structure_only = false;
  try {
    Args a(rest, {"tick", "assets", "results"}, {"json", "help", "structure"});
    structure_only = a.has("structure");
    if (structure_only && action != "info") throw UsageError("--structure is for info");
    if (a.has("assets")) ::setenv("KENKA_ASSETS", a.str("assets", "").c_str(), 1);
    results_url = a.str("results", "");
    if (path.empty()) throw UsageError("which replay? (kenka replay " + action + " FILE)");
    if (action == "seek") {
      if (!a.has("tick")) throw UsageError("seek needs --tick N");
      tick = a.integer_at_least("tick", 0, 0);
    }
    json = a.has("json");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka replay: %s\n", e.what());
    return 2;
  }
  try {
    const Replay r = read_replay(replay_path_of(path, results_url));
    if (action == "info") {
      std::printf("replay %s: version %u, %" PRIu64 " bytes in %d chunks\n", path.c_str(), r.version, r.bytes,
                  r.chunks);
      std::printf("  build      %s%s\n", r.build.c_str(), r.build == build_id() ? " (this build)" : "");
      std::printf("  length     %" PRIu64 " ticks (%.2f s), %zu hashes, %zu keyframes%s\n", r.ticks, r.ticks / 120.0,
                  r.hashes.size(), r.keyframes.size(), r.finished ? "" : " (unfinished: no end mark)");
      std::size_t deltas = 0;
      for (const auto& [tick, k] : r.keyframes) deltas += k.delta ? 1 : 0;
      const double minutes = std::max(r.ticks / 7200.0, 1.0 / 7200.0);
      std::printf("  bytes      inputs %.2f MB, keyframes %.2f MB (%zu whole, %zu deltas), %.2f MB a minute of match\n",
                  r.input_bytes / 1e6, r.keyframe_bytes / 1e6, r.keyframes.size() - deltas, deltas,
                  r.bytes / 1e6 / minutes);
      for (const auto& [kite, png] : r.textures) {
        std::uint32_t w = 0, h = 0;
        png_size(png, w, h);  // the reader has held it to texture_problem
        std::printf("  picture    of the kite %s: %zu bytes, %u x %u px\n", kite.c_str(), png.size(), w, h);
      }
      std::printf("  config\n");
      std::string line;
      for (char ch : r.config_text) {
        if (ch == '\n') {
          std::printf("    %s\n", line.c_str());
          line.clear();
        } else {
          line += ch;
        }
      }
      if (!structure_only) print_events_and_result(r);
      return 0;
    }
    const AeroTable aero = AeroTable::load(asset_dir() + "/aero/flat_kite.aero");
    if (action == "verify") {
      // An hour's match takes minutes to play again: where a person watches, a line that
      // says how far it is.
      const bool tty = ::isatty(2);
      const auto t0 = std::chrono::steady_clock::now();
      const auto progress = [&](std::uint64_t tick, std::uint64_t ticks) {
        if (!tty || tick % 1200 != 0) return;
        const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double done = static_cast<double>(tick) / static_cast<double>(std::max<std::uint64_t>(ticks, 1));
        std::fprintf(stderr, "\r\033[Kverifying: %.0f of %.0f s of match, %.0f s left", tick / 120.0, ticks / 120.0,
                     done > 0 ? spent * (1 - done) / done : 0.0);
      };
      const VerifyResult v = verify_replay(r, aero, progress);
      if (tty) std::fputs("\r\033[K", stderr);
      if (!v.note.empty()) std::printf("note: %s\n", v.note.c_str());
      if (!r.finished) std::printf("note: the recording has no end mark (it was cut short); verifying what is there\n");
      if (v.engine_errors > 0)
        std::printf("note: the step reported %d errors in the replay, the first: %s\n", v.engine_errors,
                    v.first_engine_error.c_str());
      if (!v.ok) {
        std::printf("DIVERGES at tick %" PRId64 " (%.2f s): the %s differs from the recording%s\n",
                    v.first_divergent_tick, v.first_divergent_tick / 120.0, v.divergence.c_str(),
                    v.note.empty() ? "" : "; the builds differ, so the physics may have changed");
        return 1;
      }
      if (!v.complete) {
        if (v.hashes_checked == 0) {
          std::printf("NOT VERIFIED: the replay holds no state hash (%" PRIu64 " ticks replayed, %" PRIu64
                      " keyframes match)\n",
                      v.ticks, v.keyframes_checked);
        } else {
          std::printf("NOT VERIFIED: no state hash from tick %" PRIu64 " to %" PRIu64
                      " (%.1f s; at most %.0f s is "
                      "allowed); elsewhere %" PRIu64 " state hashes and %" PRIu64 " keyframes match\n",
                      v.longest_unhashed_from, v.longest_unhashed_from + v.longest_unhashed_ticks,
                      v.longest_unhashed_ticks / 120.0, kMaxUnhashedTicks / 120.0, v.hashes_checked,
                      v.keyframes_checked);
        }
        return 3;
      }
      std::printf("verified: %" PRIu64 " ticks replayed, %" PRIu64 " state hashes and %" PRIu64 " keyframes match\n",
                  v.ticks, v.hashes_checked, v.keyframes_checked);
      return 0;
    }
    const Match m = seek_replay(r, aero, static_cast<std::uint64_t>(tick));
    const std::uint64_t hash = state_hash(m.state);
    const auto stored = r.hashes.find(m.state.tick);
    const char* check = stored == r.hashes.end() ? "no stored hash here"
                        : stored->second == hash ? "matches the recording"
                                                 : "DIFFERS from the recording";
    if (json) {
      Json out{
          {"tick", m.state.tick}, {"t_s", m.state.tick * m.model.dt_s}, {"state_hash", hex16(hash)}, {"check", check}};
      Json& kites = out["kites"] = Json::array();
      for (std::size_t i = 0; i < m.state.fliers.size(); ++i) {
        const auto& k = m.state.fliers[i].kite.x;
        kites.push_back({{"x", k.x()},
                         {"y", k.y()},
                         {"z", k.z()},
                         {"cut", m.state.fliers[i].line_cut},
                         {"score", i < m.state.progress.score.size() ? m.state.progress.score[i] : 0.0},
                         {"hand_tension_n", hand_tension_n(m.state.fliers[i])},
                         {"hand", {m.state.fliers[i].hand.x(), m.state.fliers[i].hand.y(), m.state.fliers[i].hand.z()}},
                         {"workspace_m", i < m.state.players.size()
                                             ? Json{m.state.players[i].workspace_m.x(), m.state.players[i].workspace_m.y(),
                                                    m.state.players[i].workspace_m.z()}
                                             : Json()}});
      }
      print_json(out);
    } else {
      std::printf("tick %" PRIu64 " (%.2f s): state hash %016" PRIx64 " (%s)\n", m.state.tick,
                  m.state.tick * m.model.dt_s, hash, check);
      for (std::size_t i = 0; i < m.state.fliers.size(); ++i) {
        const auto& k = m.state.fliers[i].kite.x;
        std::printf("  %-12s kite at (%.1f, %.1f, %.1f) m%s, %.1f points, hand pulled %.1f N\n",
                    m.model.ground_players.players[i].name.c_str(), k.x(), k.y(), k.z(),
                    m.state.fliers[i].line_cut ? ", line cut" : "",
                    i < m.state.progress.score.size() ? m.state.progress.score[i] : 0.0,
                    hand_tension_n(m.state.fliers[i]));
      }
    }
    return stored != r.hashes.end() && stored->second != hash ? 1 : 0;
  } catch (const ReplayError& e) {
    std::fprintf(stderr, "kenka replay: %s\n", e.what());
    return 2;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka replay: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "kenka replay: %s\n", e.what());
    return 2;
  }
}

}  // namespace kenka::cli
