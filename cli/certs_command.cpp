// kenka certs: a match authority for the secure mode (issue #33, cli/match_authority.hpp).
#include <cstdio>
#include <ctime>
#include <stdexcept>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/match_authority.hpp"

namespace kenka::cli {

namespace {

const char* kHelp =
    "usage: kenka certs init DIR [--days N]\n"
    "       kenka certs issue DIR NAME --role host|player|spectator [--days N]\n"
    "\n"
    "Makes what the secure mode (`--secure FOLDER` on host, join, bot and spectate) needs: DDS\n"
    "Security's authentication, access control and encryption of every kenka topic, with\n"
    "Cyclone DDS's plugins. In it, a participant without a certificate from the match's\n"
    "authority cannot even discover the match.\n"
    "\n"
    "  init DIR    a match authority in DIR: its key (ca.key.pem, mode 0600: keep it to\n"
    "              yourself), its certificate (ca.pem) and the governance document it signs\n"
    "              (governance.p7s): authenticated participants only, on domains 0 to 230,\n"
    "              every kenka topic's discovery and data encrypted, reading and writing by\n"
    "              permission. An authority already there is never overwritten.\n"
    "  issue DIR NAME --role ROLE\n"
    "              one participant's folder DIR/NAME: its key, its certificate (CN=NAME)\n"
    "              signed by the authority, its permissions signed by it, and copies of the\n"
    "              authority's certificate and governance. Hand the folder (and only it) to\n"
    "              the one who runs that participant. ROLE: host (writes the announcement,\n"
    "              replies, snapshots, events and feeds), player (a person or a bot: writes\n"
    "              its join requests and inputs, only under its own NAME), spectator (writes\n"
    "              its join request, reads).\n"
    "  --days N    how long the certificate is good for, 1 to 3650 (default 365; init: 3650)\n"
    "\n"
    "For example, a LAN match: `kenka certs init match-ca`, then `kenka certs issue match-ca\n"
    "hostbox --role host` and `kenka certs issue match-ca alice --role player`; the host runs\n"
    "`kenka host --secure match-ca/hostbox`, alice `kenka join --secure alice` with the folder\n"
    "she was given. docs/protocol.md, \"Secure mode\", says more.\n"
    "\n"
    "Exit status: 0 made, 1 it could not be made (the message says why), 2 bad arguments.\n";

}  // namespace

int certs_command(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
    std::fputs(kHelp, argv.empty() ? stderr : stdout);
    return argv.empty() ? 2 : 0;
  }
  const std::string what = argv[0];
  try {
    if (what == "init") {
      if (argv.size() < 2 || argv[1].rfind("--", 0) == 0)
        throw UsageError("certs init wants a folder: kenka certs init DIR");
      const Args a(std::vector<std::string>(argv.begin() + 2, argv.end()), {"days"}, {});
      const int days = static_cast<int>(a.integer_in("days", 3650, 1, 3650));
      try {
        init_authority(argv[1], days);
      } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "kenka certs init: %s\n", e.what());
        return 1;
      }
      std::printf(
          "match authority in %s: ca.pem (its certificate), governance.p7s; keep ca.key.pem to yourself\n"
          "next: kenka certs issue %s NAME --role host|player|spectator\n",
          argv[1].c_str(), argv[1].c_str());
      return 0;
    }
    if (what == "issue") {
      if (argv.size() < 3 || argv[1].rfind("--", 0) == 0 || argv[2].rfind("--", 0) == 0)
        throw UsageError("certs issue wants a folder and a name: kenka certs issue DIR NAME --role ROLE");
      const Args a(std::vector<std::string>(argv.begin() + 3, argv.end()), {"days", "role"}, {});
      if (!a.has("role")) throw UsageError("certs issue: --role host, player or spectator");
      Role role;
      const std::string r = a.str("role", "");
      if (!parse_role(r, role)) throw UsageError("--role: host, player or spectator, not '" + r + "'");
      const int days = static_cast<int>(a.integer_in("days", 365, 1, 3650));
      const std::time_t now = std::time(nullptr);
      try {
        issue_identity(argv[1], argv[2], role, now - 60, now + days * 86400L);
      } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "kenka certs issue: %s\n", e.what());
        return 1;
      }
      std::printf("%s/%s: the %s %s's identity, good for %d days; hand over the folder, then: --secure %s/%s\n",
                  argv[1].c_str(), argv[2].c_str(), role_name(role), argv[2].c_str(), days, argv[1].c_str(),
                  argv[2].c_str());
      return 0;
    }
    throw UsageError("certs: init or issue, not '" + what + "'");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka certs: %s\n", e.what());
    return 2;
  }
}

}  // namespace kenka::cli
