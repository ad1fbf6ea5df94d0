// kenka host: the authoritative match server on Cyclone DDS.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/json_out.hpp"
#include "cli/results_command.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/replay.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/secure_mode.hpp"
#include "server/match_host.hpp"
#include "server/match_offer.hpp"

namespace kenka::cli {

namespace {

const char* kHelp =
    "usage: kenka host [options]\n"
    "\n"
    "Hosts a match over DDS: announces it, lets players and bots join (`kenka join`, `kenka bot`),\n"
    "runs the world at a fixed tick from their inputs, sends them snapshots, events and their\n"
    "haptic feed, writes the replay as it goes and ends the match by its rules. Prints who\n"
    "joined, the events and the result; with --json, one JSON object a line.\n"
    "\n"
    "options:\n"
    "  --arena NAME|PATH   meadow (default), riverbank, town, hill, valley or an .arena file\n"
    "  --slots N           players, 2 to 16 (default: the bots and one more, at least 2)\n"
    "  --bots LIST         the host's own bots in the first slots: flier, fighter, chaos\n"
    "  --id NAME           the match's id, that clients join by (default <arena>-<4 hex digits>)\n"
    "  --label L           what players filter on (kenka list --label, kenka join --any --label)\n"
    "  --tick HZ           world ticks a second, 30..240 (default 120)\n"
    "  --snapshot HZ       snapshots a second, dividing the tick (default 60)\n"
    "  --start-when-full   start when every slot is taken (the default)\n"
    "  --start-after S     start S seconds after announcing, whoever has joined\n"
    "  --seconds S         match length, the rules' clock (default 180)\n"
    "  --record FILE       write the replay (`kenka replay verify FILE` checks it)\n"
    "  --domain ID         DDS domain, 0..230 (default 0); each id is its own network\n"
    "  --kites LIST        kite designs by slot, repeated as needed (default rectangle); each\n"
    "                      within a match's limits: 3 m, 1 kg, 64 outline points at most\n"
    "  --line M            line length, 5..500 (default 50)\n"
    "  --manja LIST        glass coating by slot, 0..1, repeated (default 1)\n"
    "  --wind M/S          wind at 10 m (default 6)     --gusts F  gust intensity (default 0.1)\n"
    "  --seed N            seeds the gusts, the launch and chaos bots (default 1)\n"
    "  --teams             two teams: odd slots against even ones\n"
    "  --budget KBIT/S     each client's snapshots and haptic feed, 32..100000 (default 256):\n"
    "                      a player's own kite goes in every snapshot, the others' kites and\n"
    "                      the lines' shapes as the budget allows (docs/protocol.md)\n"
    "  --pace on|off       send snapshots at a steady point of each tick, late enough for 99\n"
    "                      steps in 100 (default on): an input's answer comes a tick after it\n"
    "  --spectators N      spectators admitted at once, 0..256 (default 32)\n"
    "  --results STORE     keep the finished match, its players' places, points and cuts,\n"
    "                      and their new ratings in a results store: `default` for\n"
    "                      $XDG_DATA_HOME/kenka/results.sqlite, or a SQLite file (`kenka\n"
    "                      ratings`, `kenka results` read it); a store that is locked or\n"
    "                      down loses nothing: the result waits in $XDG_STATE_HOME/kenka/\n"
    "                      results-spool and goes with the next match that reaches it\n"
    "  --secure FOLDER     secure mode (DDS Security): the host's identity from\n"
    "                      `kenka certs issue AUTHORITY NAME --role host`; only participants\n"
    "                      with certificates from that authority can discover the match\n"
    "  --threads N         wind threads (default 2); with 2 or more each wind step runs\n"
    "                      ahead on N - 1 of them, off the tick; the same match either way\n"
    "  --json              the log as JSON lines\n"
    "  --assets DIR        asset folder (default $KENKA_ASSETS or the source tree's assets/)\n"
    "\n"
    "The host signs what it sends with a key made for the match and prints its fingerprint:\n"
    "players can pin it (kenka join --host-key FP). Inputs count only with a MAC under the\n"
    "session key each player agrees with the host as it joins (docs/protocol.md, \"Trust\").\n"
    "DDS stays on the loopback interface (assets/dds/loopback.xml) unless CYCLONEDDS_URI names\n"
    "another configuration; docs/protocol.md says how to play over a LAN.\n"
    "Exit status: 0 the match ended (or was stopped with Ctrl-C), 1 it failed, 2 bad arguments.\n";

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  g_stop.store(true);
}

}  // namespace

int host_command(const std::vector<std::string>& argv) {
  server::HostSettings hs;
  bool json = false;
  bool keep = false;  // --results
  std::string results_url;
  try {
    Args a(argv, {"arena",  "slots",  "bots",       "id",      "tick",   "snapshot", "start-after", "seconds",
                  "record", "domain", "spectators", "kites",   "line",   "manja",    "wind",        "gusts",
                  "seed",   "budget", "pace",       "threads", "assets", "secure",   "results",     "label"},
           {"start-when-full", "teams", "json", "help"});
    if (a.has("help")) {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (a.has("assets")) ::setenv("KENKA_ASSETS", a.str("assets", "").c_str(), 1);
    server::MatchOffer o;
    o.arena = hs.arena_ref = a.str("arena", "meadow");
    o.bots = a.has("bots") ? split_list(a.str("bots", "")) : std::vector<std::string>{};
    o.slots = static_cast<int>(a.integer_in("slots", std::max<long long>(2, static_cast<long long>(o.bots.size()) + 1),
                                            kMinPlayers, kMaxPlayers));
    hs.tick_hz = static_cast<int>(a.integer_in("tick", 120, 30, 240));
    hs.snapshot_hz = static_cast<int>(a.integer_in("snapshot", std::min(60, hs.tick_hz), 1, hs.tick_hz));
    if (hs.tick_hz % hs.snapshot_hz != 0) {
      throw UsageError("--snapshot " + std::to_string(hs.snapshot_hz) + " must divide the tick rate " +
                       std::to_string(hs.tick_hz));
    }
    if (a.has("start-when-full") && a.has("start-after")) {
      throw UsageError("--start-when-full and --start-after: choose one");
    }
    hs.start_when_full = !a.has("start-after");
    hs.start_after_s = a.num("start-after", 0.0);
    if (!(hs.start_after_s >= 0.0 && hs.start_after_s <= 3600.0)) throw UsageError("--start-after must be 0 to 3600 s");
    o.seconds = a.num("seconds", 180.0);
    if (!(o.seconds > 0.0 && o.seconds <= 3600.0)) throw UsageError("--seconds must be in (0, 3600]");
    hs.record = a.str("record", "");
    if (!hs.record.empty()) require_writable("record", hs.record);
    hs.domain = static_cast<int>(a.integer_in("domain", 0, 0, 230));
    o.kites = a.list("kites", "rectangle");
    o.manja.clear();
    for (const std::string& m : a.list("manja", "1")) o.manja.push_back(parse_coating(m));
    o.line_m = a.num("line", 50.0);
    if (!(o.line_m >= 5.0 && o.line_m <= 500.0)) throw UsageError("--line must be 5 to 500 m");
    o.teams = a.has("teams");
    o.wind_m_s = a.num("wind", 6.0);
    if (!(o.wind_m_s >= 0.0 && o.wind_m_s <= 30.0)) throw UsageError("--wind must be 0 to 30 m/s");
    o.gusts = a.num("gusts", 0.1);
    if (!(o.gusts >= 0.0 && o.gusts <= 0.5)) throw UsageError("--gusts must be 0 to 0.5");
    o.seed = static_cast<std::uint64_t>(a.integer_at_least("seed", 1, 0));
    o.label = hs.label = a.str("label", "");
    try {
      hs.config = server::offer_config(o);
    } catch (const server::OfferError& e) {
      throw UsageError(std::string("--") + e.what());
    }
    MatchConfig& c = hs.config;
    c.wind_hz = std::max(1, std::min(c.wind_hz, hs.tick_hz));
    hs.budget_kbit_s = static_cast<double>(a.integer_in("budget", 256, 32, 100000));
    const std::string pace = a.str("pace", "on");
    if (pace != "on" && pace != "off") throw UsageError("--pace: on or off, not '" + pace + "'");
    hs.pace_snapshots = pace == "on";
    hs.threads = static_cast<int>(a.integer_in("threads", 2, 1, 16));
    hs.match_id = a.str("id", "");
    if (hs.match_id.empty()) hs.match_id = server::fresh_match_id(c.arena.name);
    if (hs.match_id.size() > 32) throw UsageError("--id is at most 32 characters");
    if (const std::string why = server::match_id_problem(hs.match_id); !why.empty()) throw UsageError("--id: " + why);
    hs.max_spectators = static_cast<int>(a.integer_in("spectators", 32, 0, 256));
    hs.secure_dir = a.str("secure", "");
    keep = a.has("results");
    results_url = a.str("results", "");
    if (results_url == "default") results_url.clear();
    json = a.has("json");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka host: %s\n", e.what());
    return 2;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka host: %s\n", e.what());
    return 2;
  }
  const server::HostLog log = [json](const std::string& text, const Json& js) {
    if (json) {
      if (!js.is_null()) print_json(js);
    } else {
      std::printf("%s\n", text.c_str());
    }
    std::fflush(stdout);
  };
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    if (!hs.secure_dir.empty()) {
      const net::SecureIdentity id = net::load_secure_identity(hs.secure_dir);
      if (id.role != "host")
        throw UsageError("--secure " + hs.secure_dir + " is a " + id.role +
                         "'s identity; the host needs one issued --role host");
    }
    const std::string dds = net::use_loopback_config_unless_set();
    if (!json) std::printf("DDS: %s\n", dds.c_str());
    if (keep) check_store(results_url, log);
    server::MatchHost host(hs, AeroTable::load(asset_dir() + "/aero/flat_kite.aero"), log);
    const int rc = host.run(g_stop);
    if (keep && host.result()) keep_result(results_url, "", *host.result(), log);
    return rc;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka host: %s\n", e.what());
    return 2;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka host: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "kenka host: %s\n", e.what());
    return 2;
  } catch (const ReplayError& e) {  // the config (a kite given by path) or --record's file
    std::fprintf(stderr, "kenka host: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka host: %s\n", e.what());
    return 1;
  }
}

}  // namespace kenka::cli
