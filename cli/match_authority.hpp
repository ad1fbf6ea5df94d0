// A match authority for kenka's secure mode (issue #33, docs/protocol.md "Secure mode"): the
// certificate authority and the signed documents that Cyclone DDS's Security plugins want, made
// with the OpenSSL library. `init` makes the authority's key and self-signed certificate and a
// governance document, signed by it, that turns on authentication, access control and
// encryption of every topic on kenka's domains; `issue` makes one participant's key, its
// identity certificate and its permissions document (by role: what it may publish and
// subscribe), all in one folder to hand over, which `--secure FOLDER` then uses.
#pragma once

#include <ctime>
#include <string>

namespace kenka::cli {

enum class Role { Host, Player, Spectator };
bool parse_role(const std::string& text, Role& out);
const char* role_name(Role r);

// Throws std::runtime_error naming the file and the reason. `dir` must not hold an authority
// yet: one is never overwritten.
void init_authority(const std::string& dir, int days);

// `dir/name/`, made: key.pem (0600), cert.pem, permissions.p7s, and copies of the authority's
// certificate (identity_ca.pem, permissions_ca.pem) and governance.p7s. Valid from `not_before`
// to `not_after` (seconds since the epoch). `name` is its certificate's CN and the name its
// inputs are written under: letters, digits, '.', '_' and '-'.
void issue_identity(const std::string& dir, const std::string& name, Role role, std::time_t not_before,
                    std::time_t not_after);

// The subject a participant's certificate names, as its permissions name it.
std::string subject_of(const std::string& name);

}  // namespace kenka::cli
