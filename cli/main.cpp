// kenka: one program, one subcommand per job.
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "kenka/replay.hpp"
#include "kenka/scenario.hpp"
#include "protocol/kenka.h"

namespace {

const char* kUsage =
    "kenka - an authoritative server and simulator for kenka-dako, the Japanese fighting-kite game\n"
    "\n"
    "usage: kenka <command> [options]\n"
    "\n"
    "commands:\n"
    "  fly      fly one kite in uniform wind or over an arena and report how it settles\n"
    "  kite     make your own kite: a design from a drawing or a photo\n"
    "  wind     run the wind over an arena alone: its cost, divergence, speeds, pictures\n"
    "  match    a headless match between bots: kites that hook, saw and cut each other\n"
    "  replay   what a match replay holds, whether it still plays the same, seek in it\n"
    "  host     host a match over DDS for players and bots to join\n"
    "  serve    a server that stays up: many matches at once, one after another, with\n"
    "           results, ratings and metrics\n"
    "  list     the matches announced on the network, by any host\n"
    "  join     join a hosted match as a player\n"
    "  bot      a bot player in its own process, joining a hosted match over DDS\n"
    "  spectate watch a hosted match: a live stream for browsers and/or a video file\n"
    "  certs    a match authority and its participants' certificates, for the secure mode\n"
    "  ratings  the leaderboard: every player's Glicko-2 rating from the matches kept\n"
    "  results  the matches kept: who came where, their cuts, their replays\n"
    "  help     show this text, or `kenka help <command>` for a command's options\n"
    "  version  the program's version, its protocol's and its replay format's, and its assets\n"
    "\n"
    "Run `kenka <command> --help` for the options of a command.\n";

int dispatch(std::vector<std::string> args) {
  if (args.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string cmd = args[0];
  args.erase(args.begin());
  if (cmd == "--version" || cmd == "version") {
    std::printf("kenka %s (build %s)\nprotocol %u, replay format %u, config text %d\nassets %s\n", KENKA_VERSION,
                kenka::build_id().c_str(), kenka_net_kProtocolVersion, kenka::kReplayVersion, 1,
                kenka::asset_dir().c_str());
    return 0;
  }
  if (cmd == "help" || cmd == "--help" || cmd == "-h") {
    if (!args.empty() && args[0] == "fly") return kenka::cli::fly_command({"--help"});
    if (!args.empty() && args[0] == "wind") return kenka::cli::wind_command({"--help"});
    if (!args.empty() && args[0] == "match") return kenka::cli::match_command({"--help"});
    if (!args.empty() && args[0] == "replay") return kenka::cli::replay_command({"--help"});
    if (!args.empty() && args[0] == "host") return kenka::cli::host_command({"--help"});
    if (!args.empty() && args[0] == "join") return kenka::cli::join_command({"--help"});
    if (!args.empty() && args[0] == "bot") return kenka::cli::bot_command({"--help"});
    if (!args.empty() && args[0] == "spectate") return kenka::cli::spectate_command({"--help"});
    if (!args.empty() && args[0] == "certs") return kenka::cli::certs_command({"--help"});
    if (!args.empty() && args[0] == "kite") return kenka::cli::kite_command({"--help"});
    if (!args.empty() && args[0] == "ratings") return kenka::cli::ratings_command({"--help"});
    if (!args.empty() && args[0] == "results") return kenka::cli::results_command({"--help"});
    if (!args.empty() && args[0] == "serve") return kenka::cli::serve_command({"--help"});
    if (!args.empty() && args[0] == "list") return kenka::cli::list_command({"--help"});
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (cmd == "fly") return kenka::cli::fly_command(args);
  if (cmd == "wind") return kenka::cli::wind_command(args);
  if (cmd == "match") return kenka::cli::match_command(args);
  if (cmd == "replay") return kenka::cli::replay_command(args);
  if (cmd == "host") return kenka::cli::host_command(args);
  if (cmd == "join") return kenka::cli::join_command(args);
  if (cmd == "bot") return kenka::cli::bot_command(args);
  if (cmd == "spectate") return kenka::cli::spectate_command(args);
  if (cmd == "certs") return kenka::cli::certs_command(args);
  if (cmd == "kite") return kenka::cli::kite_command(args);
  if (cmd == "ratings") return kenka::cli::ratings_command(args);
  if (cmd == "results") return kenka::cli::results_command(args);
  if (cmd == "serve") return kenka::cli::serve_command(args);
  if (cmd == "list") return kenka::cli::list_command(args);
  std::fprintf(stderr, "kenka: unknown command '%s' (try `kenka --help`)\n", cmd.c_str());
  return 2;
}

}  // namespace

// Every command catches what its input can cause and says so; this is the net under them, so
// that no exception escapes main as an abort (issue #34): one line, exit 2.
int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  try {
    return dispatch(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "kenka %s: out of memory\n", cmd.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka %s: %s\n", cmd.c_str(), e.what());
  }
  return 2;
}
