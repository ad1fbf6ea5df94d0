// kenka list (issue #36): every match announced on the domain, by any host.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <thread>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/json_out.hpp"
#include "client/match_directory.hpp"
#include "protocol/dds_util.hpp"

namespace kenka::cli {

namespace {

const char* kHelp =
    "usage: kenka list [--watch] [--label L] [--json] [options]\n"
    "\n"
    "Every match announced on the DDS domain, by any host: its id, its host (the machine's name\n"
    "and addresses, as its DDS participant gives them), its label and arena, its phase, its\n"
    "players (people + bots) and free slots, the time left (in the lobby: to its start, or\n"
    "`when full`; running: on its clock) and the announcement's age (a host writes one a second:\n"
    "an age past 2 s is a host that is slow or gone). Join one with `kenka join --match ID`, or\n"
    "the one that starts soonest with `kenka join --any [--label L]`.\n"
    "\n"
    "options:\n"
    "  --watch          keep the table up to date in the terminal, once a second (Ctrl-C ends)\n"
    "  --label L        only matches with this label (casual, ranked, duel, ...)\n"
    "  --wait S         how long to listen before the table (default 2; announcements are kept\n"
    "                   for late comers, so a host's arrive within a moment of discovery)\n"
    "  --json           one JSON array (with --watch: one a second)\n"
    "  --domain ID      DDS domain, 0..230 (default 0)\n"
    "  --secure FOLDER  secure mode: an identity folder (kenka certs issue)\n"
    "  --assets DIR     asset folder (for the DDS configuration)\n"
    "\n"
    "Exit status: 0 (also when no match is announced), 2 bad arguments or DDS.\n";

std::atomic<bool> g_stop{false};
extern "C" void on_list_signal(int) {
  g_stop.store(true);
}

std::string time_text(const client::ListedMatch& m) {
  char b[32];
  const double t = m.time_left_s();
  if (m.phase == kenka_net_LOBBY && t < 0.0) return "when full";
  if (m.phase != kenka_net_LOBBY && m.phase != kenka_net_RUNNING) return "-";
  std::snprintf(b, sizeof b, "%s%d:%02d", m.phase == kenka_net_LOBBY ? "in " : "", static_cast<int>(t) / 60,
                static_cast<int>(t) % 60);
  return b;
}

// Cyclone's locators ("udp/192.168.1.7:7410@3,udp/10.0.0.2:7410@3") as the machine's addresses
// ("192.168.1.7, 10.0.0.2"): the DDS ports mean nothing to a player.
std::string addresses(const std::string& locators) {
  std::string out;
  std::size_t start = 0;
  while (start < locators.size()) {
    std::size_t end = locators.find(',', start);
    if (end == std::string::npos) end = locators.size();
    std::string l = locators.substr(start, end - start);
    if (auto slash = l.find('/'); slash != std::string::npos) l = l.substr(slash + 1);
    if (auto at = l.rfind('@'); at != std::string::npos) l.resize(at);
    if (!l.empty() && l.front() == '[') {
      l = l.substr(1, l.find(']') == std::string::npos ? std::string::npos : l.find(']') - 1);
    } else if (auto colon = l.rfind(':'); colon != std::string::npos && l.find(':') == colon) {
      l.resize(colon);
    }
    if (!l.empty() && out.find(l) == std::string::npos) out += (out.empty() ? "" : ", ") + l;
    start = end + 1;
  }
  return out;
}

std::string table(const std::vector<client::ListedMatch>& ms, std::uint64_t dropped) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-24s %-22s %-9s %-10s %-8s %-13s %-5s %-10s %s\n", "MATCH", "HOST", "LABEL",
                "ARENA", "PHASE", "PLAYERS", "FREE", "TIME", "AGE");
  out += line;
  for (const client::ListedMatch& m : ms) {
    std::string host = m.host_name.empty() ? m.participant.substr(0, 12) : m.host_name;
    if (const std::string at = addresses(m.host_address); !at.empty()) host += " " + at;
    if (m.protocol != kenka_net_kProtocolVersion) {
      std::snprintf(line, sizeof line, "%-24s %-22s (speaks protocol %u; this kenka speaks %u)\n", m.id.c_str(),
                    host.c_str(), m.protocol, kenka_net_kProtocolVersion);
      out += line;
      continue;
    }
    const std::string players = std::to_string(m.humans) + "+" + std::to_string(m.bots) + " bots";
    std::snprintf(line, sizeof line, "%-24s %-22s %-9s %-10s %-8s %-13s %-5s %-10s %.1f s\n", m.id.c_str(),
                  host.c_str(), m.label.empty() ? "-" : m.label.c_str(), m.arena.c_str(), m.phase_name(),
                  players.c_str(), (std::to_string(m.free_slots) + "/" + std::to_string(m.slots)).c_str(),
                  time_text(m).c_str(), m.age_s);
    out += line;
  }
  if (ms.empty()) out += "(no match announced)\n";
  if (dropped) out += std::to_string(dropped) + " announcements whose signature did not verify were dropped\n";
  return out;
}

Json json_of(const std::vector<client::ListedMatch>& ms) {
  Json arr = Json::array();
  for (const client::ListedMatch& m : ms) {
    arr.push_back(Json{{"match", m.id},
                       {"host", m.host_name},
                       {"addresses", addresses(m.host_address)},
                       {"locators", m.host_address},
                       {"participant", m.participant},
                       {"host_key", m.host_key},
                       {"protocol", m.protocol},
                       {"label", m.label},
                       {"arena", m.arena},
                       {"phase", m.phase_name()},
                       {"slots", m.slots},
                       {"free_slots", m.free_slots},
                       {"people", m.humans},
                       {"bots", m.bots},
                       {"time_left_s", m.time_left_s()},
                       {"age_s", m.age_s}});
  }
  return arr;
}

}  // namespace

int list_command(const std::vector<std::string>& argv) {
  bool watch = false, json = false;
  std::string label, secure;
  int domain = 0;
  double wait_s = 2.0;
  try {
    Args a(argv, {"label", "wait", "domain", "secure", "assets"}, {"watch", "json", "help"});
    if (a.has("help")) {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (a.has("assets")) ::setenv("KENKA_ASSETS", a.str("assets", "").c_str(), 1);
    watch = a.has("watch");
    json = a.has("json");
    label = a.str("label", "");
    wait_s = a.num("wait", 2.0);
    if (!(wait_s >= 0.0 && wait_s <= 600.0)) throw UsageError("--wait must be 0 to 600 s");
    domain = static_cast<int>(a.integer_in("domain", 0, 0, 230));
    secure = a.str("secure", "");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka list: %s\n", e.what());
    return 2;
  }
  try {
    net::use_loopback_config_unless_set();
    net::Owned participant(net::make_participant(domain, secure));
    client::MatchDirectory dir(participant.get());
    std::signal(SIGINT, on_list_signal);
    std::signal(SIGTERM, on_list_signal);
    const auto t0 = std::chrono::steady_clock::now();
    const auto since = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    while (since() < wait_s && !g_stop.load()) {
      dir.poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const bool tty = ::isatty(STDOUT_FILENO) == 1;
    do {
      dir.poll();
      std::vector<client::ListedMatch> ms = dir.matches();
      if (!label.empty()) std::erase_if(ms, [&](const client::ListedMatch& m) { return m.label != label; });
      if (json) {
        print_json(json_of(ms));
      } else {
        // In place: the cursor home and the screen cleared (only on a terminal).
        if (watch && tty) std::fputs("\033[H\033[2J", stdout);
        std::fputs(table(ms, dir.unsigned_dropped()).c_str(), stdout);
        if (watch) std::fputs(tty ? "" : "\n", stdout);
      }
      std::fflush(stdout);
      for (int i = 0; watch && i < 50 && !g_stop.load(); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        dir.poll();
      }
    } while (watch && !g_stop.load());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka list: %s\n", e.what());
    return 2;
  }
}

}  // namespace kenka::cli
