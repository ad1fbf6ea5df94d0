// kenka's secure mode (issue #33, docs/protocol.md "Secure mode"): a participant that speaks DDS
// Security through Cyclone's plugins (authentication, access control, cryptography), with the
// identity folder `kenka certs issue` made for it. In it a participant without a certificate
// from the match's authority cannot discover the match, every kenka topic is encrypted, and
// permissions say who may write what: only the host the host's topics, and a player its join
// requests and inputs only in the partition named after its certificate.
#pragma once

#include <dds/dds.h>

#include <string>

namespace kenka::net {

struct SecureIdentity {
  std::string dir;   // empty: the default mode
  std::string name;  // its certificate's CN: the partition its requests and inputs go in
  std::string role;  // host, player or spectator
  bool on() const { return !dir.empty(); }
};

// Reads `dir` (as `kenka certs issue` made it). Throws NetError naming a file that is missing.
SecureIdentity load_secure_identity(const std::string& dir);

// Sets the DDS Security properties on a participant's QoS.
void set_security(dds_qos_t* qos, const SecureIdentity& id);

// The partition a client's join requests and inputs go in, and the host's pattern for them.
std::string from_partition(const std::string& match_id, const std::string& name);
std::string from_partitions(const std::string& match_id);
// The name in a partition `from_partition` made, or empty where it is not one.
std::string name_of_from_partition(const std::string& match_id, const std::string& partition);

}  // namespace kenka::net
