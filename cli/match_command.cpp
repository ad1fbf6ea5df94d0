// kenka match: a headless match between bots, in-process, with its events and result.
#include <unistd.h>

#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/json_out.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/bots.hpp"
#include "kenka/match.hpp"
#include "kenka/replay.hpp"

namespace kenka::cli {

namespace {

const char* kHelp =
    "usage: kenka match [options]\n"
    "\n"
    "Plays a headless match between bots: kites on a shared simulated wind over an arena, lines\n"
    "that hook, saw and cut each other, players walking on the ground. Prints the match's\n"
    "events (start, contact, cut, kite down, end) and the result; with --json, one JSON object.\n"
    "\n"
    "options:\n"
    "  --arena NAME|PATH  meadow (default), riverbank, town, hill, valley or an .arena file\n"
    "  --bots LIST        one bot per player, 2 to 16: flier (keeps its kite steady), fighter\n"
    "                     (crosses an opponent's line and saws at it), chaos (random valid\n"
    "                     inputs); default fighter,flier\n"
    "  --kites LIST       kite designs by player, repeated as needed (default rectangle)\n"
    "  --seconds S        match length, the rules' clock (default 180)\n"
    "  --line M           line length of every player, 5..500 (default 50)\n"
    "  --segments N       line segments (default: one a metre)\n"
    "  --manja LIST       glass coating of each player's line, 0 (plain) to 1, repeated as\n"
    "                     needed (default 1: fighting line)\n"
    "  --wind M/S         the weather's wind at 10 m (default 6)\n"
    "  --gusts F          gust intensity on the inflow, 0..0.5 (default 0.1)\n"
    "  --seed N           seeds the gusts, the launch and the chaos bots (default 1)\n"
    "  --teams            two teams: odd players against even ones\n"
    "  --threads N        threads for the wind, 1..16 (default 2); with 2 or more each wind\n"
    "                     step runs ahead on N - 1 of them beside the ticks; same result\n"
    "  --record FILE      write the match's replay (inputs, hashes, keyframes; format in\n"
    "                     docs/replay-format.md), a chunk at a time to FILE.part, moved to\n"
    "                     FILE at the end; check it with `kenka replay verify FILE`\n"
    "  --json             print the events and result as one JSON object\n"
    "  --assets DIR       asset folder (default $KENKA_ASSETS or the source tree's assets/)\n"
    "\n"
    "Exit status: 0 played, 1 the simulation failed, 2 bad arguments or asset file.\n";

}  // namespace

int match_command(const std::vector<std::string>& argv) {
  MatchConfig c;
  std::vector<BotKind> kinds;
  bool json = false;
  int threads = 2;
  std::string arena_ref, record;
  try {
    Args a(argv,
           {"arena", "bots", "kites", "seconds", "line", "segments", "manja", "wind", "gusts", "seed", "threads",
            "assets", "record"},
           {"json", "teams", "help"});
    if (a.has("help")) {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (a.has("assets")) ::setenv("KENKA_ASSETS", a.str("assets", "").c_str(), 1);
    arena_ref = a.str("arena", "meadow");
    c.arena = load_arena(resolve_arena_path(arena_ref));
    record = a.str("record", "");
    if (!record.empty()) require_writable("record", record);
    const std::vector<std::string> bots = split_list(a.str("bots", "fighter,flier"));
    if (bots.size() < kMinPlayers || bots.size() > kMaxPlayers) {
      throw UsageError("--bots needs 2 to 16 players, got " + std::to_string(bots.size()));
    }
    const std::vector<std::string> kites = a.list("kites", "rectangle");
    const std::vector<std::string> manja = a.list("manja", "1");
    const double line = a.num("line", 50.0);
    if (!(line >= 5.0 && line <= 500.0)) throw UsageError("--line must be 5 to 500 m");
    const int segments = static_cast<int>(a.integer_in("segments", static_cast<long long>(line + 0.5), 5, 1000));
    for (std::size_t i = 0; i < bots.size(); ++i) {
      BotKind k;
      if (!parse_bot_kind(bots[i], k)) {
        throw UsageError("--bots: unknown bot '" + bots[i] + "' (flier, fighter, chaos)");
      }
      kinds.push_back(k);
      PlayerConfig p;
      p.bot = bots[i];
      p.name = bots[i] + " " + std::to_string(i + 1);
      p.kite = kites[i % kites.size()];
      p.line.length_m = line;
      p.line.segments = segments;
      p.line.abrasiveness = parse_coating(manja[i % manja.size()]);
      p.team = a.has("teams") ? static_cast<int>(i % 2) : static_cast<int>(i);
      c.players.push_back(p);
    }
    c.rules.teams = a.has("teams");
    c.rules.match_s = a.num("seconds", 180.0);
    if (!(c.rules.match_s > 0.0 && c.rules.match_s <= 3600.0)) throw UsageError("--seconds must be in (0, 3600]");
    c.wind_m_s = a.num("wind", 6.0);
    if (!(c.wind_m_s >= 0.0 && c.wind_m_s <= 30.0)) throw UsageError("--wind must be 0 to 30 m/s");
    c.gustiness = a.num("gusts", 0.1);
    if (!(c.gustiness >= 0.0 && c.gustiness <= 0.5)) throw UsageError("--gusts must be 0 to 0.5");
    c.seed = static_cast<std::uint64_t>(a.integer_at_least("seed", 1, 0));
    threads = static_cast<int>(a.integer_in("threads", 2, 1, 16));
    json = a.has("json");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka match: %s\n", e.what());
    return 2;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka match: %s\n", e.what());
    return 2;
  }

  Match m;
  try {
    m = make_match(c, AeroTable::load(asset_dir() + "/aero/flat_kite.aero"));
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka match: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "kenka match: %s\n", e.what());
    return 2;
  }
  m.model.wind.solver.threads = threads;
  m.model.wind.run_ahead = threads >= 2;
  std::unique_ptr<ReplayWriter> writer;
  try {
    if (!record.empty()) writer = std::make_unique<ReplayWriter>(record, c, arena_ref, m.state);
  } catch (const ReplayError& e) {
    std::fprintf(stderr, "kenka match: %s\n", e.what());
    return 2;
  }
  BotSettings settings;
  settings.seed = c.seed;
  std::vector<MatchEvent> events;
  std::map<std::pair<int, int>, std::uint64_t> last_contact;
  const bool progress = ::isatty(2) && !json;
  const auto total = static_cast<std::uint64_t>(c.rules.match_s / m.model.dt_s + 0.5);
  const auto name = [&](int i) { return i < 0 ? std::string("-") : m.model.ground_players.players[i].name; };
  while (!m.state.progress.over) {
    Inputs in;
    for (int i = 0; i < static_cast<int>(kinds.size()); ++i) {
      in.players.push_back(bot_input(kinds[i], m.model, m.state, i, settings));
    }
    const StepReport r = step(m.model, m.state, in, m.workspace);
    if (writer) writer->record(in, m.state);
    if (!r.ok()) {
      if (progress) std::fputs("\r\033[K", stderr);
      std::fprintf(stderr, "kenka match: %s\n", r.errors.front().c_str());
      // The replay up to here is kept whole: it is what shows the error again.
      if (writer) {
        try {
          writer->finish();
          std::fprintf(stderr, "kenka match: the replay up to tick %llu is in %s\n",
                       static_cast<unsigned long long>(m.state.tick), record.c_str());
        } catch (const ReplayError& e) {
          std::fprintf(stderr, "kenka match: %s\n", e.what());
        }
      }
      return 1;
    }
    for (const MatchEvent& e : r.events) {
      // Lines that part and touch again within a second are one contact to a reader.
      if (e.kind == EventKind::Contact) {
        const auto key = std::make_pair(std::min(e.player, e.other), std::max(e.player, e.other));
        const auto it = last_contact.find(key);
        const bool again =
            it != last_contact.end() && e.tick - it->second < static_cast<std::uint64_t>(1.0 / m.model.dt_s);
        last_contact[key] = e.tick;
        if (again) continue;
      }
      events.push_back(e);
      if (json) continue;
      if (progress) std::fputs("\r\033[K", stderr);
      const double t = e.tick * m.model.dt_s;
      switch (e.kind) {
        case EventKind::Contact:
          std::printf("%7.2f s  contact   %s and %s, %.1f m up\n", t, name(e.player).c_str(), name(e.other).c_str(),
                      e.height_m);
          break;
        case EventKind::Cut:
          std::printf("%7.2f s  cut       %s's line, %.1f m up%s%s\n", t, name(e.player).c_str(), e.height_m,
                      e.other >= 0 ? ", by " : " (overloaded)", e.other >= 0 ? name(e.other).c_str() : "");
          break;
        case EventKind::KiteDown:
          std::printf("%7.2f s  down      %s's kite\n", t, name(e.player).c_str());
          break;
        default:
          std::printf("%7.2f s  %s\n", t, event_name(e.kind));
      }
    }
    if (progress && m.state.tick % 240 == 0) {
      const int width = 30, done = static_cast<int>(width * m.state.tick / std::max<std::uint64_t>(total, 1));
      std::fprintf(stderr, "\r[%.*s%*s] %.0f / %.0f s", done, "##############################", width - done, "",
                   m.state.tick * m.model.dt_s, c.rules.match_s);
    }
  }
  if (progress) std::fputs("\r\033[K", stderr);
  if (writer) {
    try {
      writer->finish();
    } catch (const ReplayError& e) {
      std::fprintf(stderr, "kenka match: %s\n", e.what());
      return 1;
    }
  }
  const std::uint64_t hash = state_hash(m.state);
  if (json) {
    Json out{{"arena", c.arena.name}, {"seconds", m.state.tick * m.model.dt_s}, {"seed", c.seed}};
    Json& list = out["events"] = Json::array();
    for (const MatchEvent& e : events) {
      list.push_back({{"t_s", e.tick * m.model.dt_s},
                      {"tick", e.tick},
                      {"kind", event_name(e.kind)},
                      {"player", e.player},
                      {"other", e.other},
                      {"height_m", e.height_m}});
    }
    Json& players = out["players"] = Json::array();
    for (std::size_t i = 0; i < c.players.size(); ++i) {
      players.push_back({{"name", name(static_cast<int>(i))},
                         {"bot", c.players[i].bot},
                         {"kite", c.players[i].kite},
                         {"team", c.players[i].team},
                         {"score", m.state.progress.score[i]},
                         {"down", m.state.progress.down[i] != 0}});
    }
    out["state_hash"] = hex16(hash);
    print_json(out);
    return 0;
  }
  std::printf("result after %.1f s on %s:\n", m.state.tick * m.model.dt_s, c.arena.name.c_str());
  for (std::size_t i = 0; i < c.players.size(); ++i) {
    std::printf("  %-12s %-9s %6.1f points%s\n", name(static_cast<int>(i)).c_str(), c.players[i].kite.c_str(),
                m.state.progress.score[i], m.state.progress.down[i] ? "  (kite down)" : "");
  }
  std::printf("state hash %016llx\n", static_cast<unsigned long long>(hash));
  return 0;
}

}  // namespace kenka::cli
