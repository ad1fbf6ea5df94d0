// kenka join and kenka bot: clients of a match host over DDS.
#include <atomic>
#include <csignal>
#include <cstdio>

#include "args.hpp"
#include "commands.hpp"
#include "dds_util.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/bots.hpp"
#include "kenka/replay.hpp"
#include "kenka/scenario.hpp"
#include "match_client.hpp"
#include "play_loop.hpp"

namespace kenka::cli {

namespace {

const char* kJoinHelp =
    "usage: kenka join [options]\n"
    "\n"
    "Joins a match hosted by `kenka host` as a player, flies your kite with your device and prints\n"
    "the match's events, your kite and the pull on your hand once a second, and a summary at the\n"
    "end (with --json, one JSON object).\n"
    "\n"
    "options:\n"
    "  --match ID        the match to join (default: the only one announced)\n"
    "  --name NAME       your name (default player)\n"
    "  --device KIND     sim (default): a simulated hand that keeps the kite flying;\n"
    "                    phantom: a PHANTOM Omni (comes with the haptic layer, issue #6)\n"
    "  --domain ID       DDS domain, 0..230 (default 0)\n"
    "  --rejoin PLAYER:TOKEN   take back your player after a lost connection (the token is\n"
    "                    printed when you join)\n"
    "  --leave-after S   leave after S seconds (default: stay to the end)\n"
    "  --timeout S       how long to look for the match (default 10)\n"
    "  --json            the summary as one JSON object\n"
    "  --assets DIR      asset folder (must match the host's; default $KENKA_ASSETS)\n"
    "\n"
    "Exit status: 0 played to the end (or left), 1 the match could not be found or joined,\n"
    "2 bad arguments.\n";

const char* kBotHelp =
    "usage: kenka bot [options]\n"
    "\n"
    "A bot player in its own process: joins a match over DDS exactly as a person does and plays\n"
    "it with one of the core's bot controllers, seeing only what the snapshots show.\n"
    "\n"
    "options:\n"
    "  --match ID      the match to join (default: the only one announced)\n"
    "  --kind KIND     flier (default: keeps its kite steady), fighter (crosses an opponent's\n"
    "                  line and saws at it), chaos (random valid inputs)\n"
    "  --name NAME     default: the kind\n"
    "  --seed N        the chaos bot's seed (default 1)\n"
    "  --domain ID     DDS domain, 0..230 (default 0)\n"
    "  --leave-after S leave after S seconds (default: stay to the end)\n"
    "  --timeout S     how long to look for the match (default 10)\n"
    "  --json          the summary as one JSON object\n"
    "  --assets DIR    asset folder (must match the host's)\n"
    "\n"
    "Exit status: 0 played to the end, 1 the match could not be found or joined, 2 bad arguments.\n";

std::atomic<bool> g_stop{false};
extern "C" void on_client_signal(int) {
  g_stop.store(true);
}

const char* kind_text(kenka_net_EventKind k) {
  switch (k) {
    case kenka_net_START:
      return "start";
    case kenka_net_CONTACT:
      return "contact";
    case kenka_net_CUT:
      return "cut";
    case kenka_net_KITE_DOWN:
      return "down";
    case kenka_net_END:
      return "end";
    case kenka_net_JOINED:
      return "joined";
    case kenka_net_LEFT:
      return "left";
    case kenka_net_RESTART:
      return "closing";
  }
  return "?";
}

int run_client(const char* who, net::ClientSettings cs, const net::Controller& controller, double leave_after_s,
               bool json) {
  std::signal(SIGINT, on_client_signal);
  std::signal(SIGTERM, on_client_signal);
  try {
    net::use_loopback_config_unless_set();
    const AeroTable aero = AeroTable::load(asset_dir() + "/aero/flat_kite.aero");
    net::MatchClient client(cs, aero);
    client.join();
    if (!json) {
      std::printf("joined match %s as player %d (%s); to rejoin: --rejoin %d:%llu\n", client.match_id().c_str(),
                  client.player(), cs.name.c_str(), client.player(), static_cast<unsigned long long>(client.token()));
      std::fflush(stdout);
    }
    const double dt = 1.0 / client.tick_hz();
    const auto on_event = [&](const net::ClientEvent& e) {
      if (json) return;
      std::printf("%7.2f s  %-8s %s\n", e.tick * dt, kind_text(e.kind), e.text.c_str());
      std::fflush(stdout);
    };
    const auto on_second = [&](const net::MatchClient& c) {
      if (json || c.player() < 0) return;
      const net::KiteView k = c.world().kite_at(
          c.player(), static_cast<double>(c.host_tick_estimate()) - c.tick_hz() / static_cast<double>(c.snapshot_hz()));
      std::printf("          kite %.1f m up, %.1f m out; hand feels %.1f N\n", k.kite.z(), k.line_m,
                  c.haptic().valid ? c.haptic().tension_n : k.tension_n);
      std::fflush(stdout);
    };
    const net::PlaySummary s = net::play(client, controller, g_stop, on_event, on_second, leave_after_s);
    if (json) {
      std::printf(
          "{\"match\":\"%s\",\"player\":%d,\"why_over\":\"%s\",\"seconds\":%.2f,\"snapshots\":%llu,"
          "\"rejected_snapshots\":%llu,\"inputs_sent\":%llu,\"events\":%llu,\"latency_p50_ms\":%.3f,"
          "\"latency_p99_ms\":%.3f,\"latency_max_ms\":%.3f,\"snapshot_bytes_per_s\":%.0f,\"score\":%.1f,"
          "\"kite_down\":%s}\n",
          client.match_id().c_str(), client.player(), s.why_over.c_str(), s.seconds,
          static_cast<unsigned long long>(s.snapshots), static_cast<unsigned long long>(s.rejected_snapshots),
          static_cast<unsigned long long>(s.inputs_sent), static_cast<unsigned long long>(s.events), s.latency_p50_ms,
          s.latency_p99_ms, s.latency_max_ms, s.snapshot_bytes_per_s, s.final_score, s.kite_down ? "true" : "false");
    } else {
      std::printf(
          "%s: %s after %.1f s; %llu snapshots (%.1f kB/s), input to snapshot %.1f ms p50, %.1f ms p99; "
          "score %.1f%s\n",
          who, s.why_over.c_str(), s.seconds, static_cast<unsigned long long>(s.snapshots),
          s.snapshot_bytes_per_s / 1000.0, s.latency_p50_ms, s.latency_p99_ms, s.final_score,
          s.kite_down ? " (kite down)" : "");
    }
    return 0;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka %s: %s\n", who, e.what());
    return 1;
  } catch (const ReplayError& e) {
    std::fprintf(stderr, "kenka %s: the host's match config: %s\n", who, e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka %s: %s\n", who, e.what());
    return 1;
  }
}

void common(const Args& a, net::ClientSettings& cs) {
  if (a.has("assets")) ::setenv("KENKA_ASSETS", a.str("assets", "").c_str(), 1);
  cs.match_id = a.str("match", "");
  cs.domain = static_cast<int>(a.integer_in("domain", 0, 0, 230));
  cs.find_timeout_s = a.num("timeout", 10.0);
  if (!(cs.find_timeout_s > 0.0 && cs.find_timeout_s <= 600.0)) throw UsageError("--timeout must be in (0, 600] s");
}

}  // namespace

int join_command(const std::vector<std::string>& argv) {
  net::ClientSettings cs;
  double leave = 0.0;
  bool json = false;
  try {
    Args a(argv, {"match", "name", "device", "domain", "rejoin", "leave-after", "timeout", "assets"}, {"json", "help"});
    if (a.has("help")) {
      std::fputs(kJoinHelp, stdout);
      return 0;
    }
    common(a, cs);
    cs.name = a.str("name", "player");
    cs.kind = "player";
    const std::string device = a.str("device", "sim");
    if (device == "phantom") {
      std::fprintf(stderr,
                   "kenka join: --device phantom: the PHANTOM backend comes with the haptic layer (issue #6); "
                   "use --device sim for now\n");
      return 1;
    }
    if (device != "sim") throw UsageError("--device: unknown device '" + device + "' (sim, phantom)");
    if (a.has("rejoin")) {
      const std::string r = a.str("rejoin", "");
      const auto colon = r.find(':');
      char* end = nullptr;
      if (colon == std::string::npos) throw UsageError("--rejoin wants PLAYER:TOKEN");
      cs.rejoin_player = static_cast<int>(std::strtol(r.substr(0, colon).c_str(), &end, 10));
      cs.rejoin_token = std::strtoull(r.substr(colon + 1).c_str(), &end, 10);
      if (cs.rejoin_token == 0) throw UsageError("--rejoin: the token is the number printed when you joined");
    }
    leave = a.num("leave-after", 0.0);
    json = a.has("json");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka join: %s\n", e.what());
    return 2;
  }
  // The simulated device: a hand that holds the stylus still at the workspace's centre while
  // its player walks to keep the kite up (the flier's judgement).
  const net::Controller sim = [](const Model& m, const State& s, int p) {
    return bot_input(BotKind::Flier, m, s, p, BotSettings{});
  };
  return run_client("join", cs, sim, leave, json);
}

int bot_command(const std::vector<std::string>& argv) {
  net::ClientSettings cs;
  double leave = 0.0;
  bool json = false;
  BotKind kind = BotKind::Flier;
  BotSettings bs;
  try {
    Args a(argv, {"match", "kind", "name", "seed", "domain", "leave-after", "timeout", "assets"}, {"json", "help"});
    if (a.has("help")) {
      std::fputs(kBotHelp, stdout);
      return 0;
    }
    common(a, cs);
    const std::string k = a.str("kind", "flier");
    if (!parse_bot_kind(k, kind)) throw UsageError("--kind: unknown bot '" + k + "' (flier, fighter, chaos)");
    cs.name = a.str("name", k);
    cs.kind = "bot";
    bs.seed = static_cast<std::uint64_t>(a.integer_at_least("seed", 1, 0));
    leave = a.num("leave-after", 0.0);
    json = a.has("json");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka bot: %s\n", e.what());
    return 2;
  }
  const net::Controller bot = [kind, bs](const Model& m, const State& s, int p) {
    return bot_input(kind, m, s, p, bs);
  };
  return run_client("bot", cs, bot, leave, json);
}

}  // namespace kenka::cli
