// For the secure mode's tests (issue #33): an identity whose certificate has already expired,
// from a real authority (cli/match_authority.hpp): `kenka certs issue` makes only ones in date.
// usage: kenka_cert_tool AUTHORITY NAME ROLE expired
#include <cstdio>
#include <ctime>
#include <stdexcept>
#include <string>

#include "cli/match_authority.hpp"

int main(int argc, char** argv) {
  if (argc != 5 || std::string(argv[4]) != "expired") {
    std::fprintf(stderr, "usage: kenka_cert_tool AUTHORITY NAME ROLE expired\n");
    return 2;
  }
  kenka::cli::Role role;
  if (!kenka::cli::parse_role(argv[3], role)) return 2;
  try {
    const std::time_t now = std::time(nullptr);
    kenka::cli::issue_identity(argv[1], argv[2], role, now - 2 * 86400, now - 86400);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka_cert_tool: %s\n", e.what());
    return 1;
  }
  return 0;
}
