#include "cli/trust_options.hpp"

#include "protocol/dds_util.hpp"
#include "protocol/keys.hpp"

namespace kenka::cli {

void read_trust_options(const Args& a, client::ClientSettings& cs) {
  cs.host_key = a.str("host-key", "");
  if (a.has("host-key") && !net::is_fingerprint(cs.host_key))
    throw UsageError("--host-key wants a key's fingerprint: 32 hex digits, as the host prints it");
  if (!a.has("secure")) return;
  try {
    cs.secure = net::load_secure_identity(a.str("secure", ""));
  } catch (const net::NetError& e) {
    throw UsageError(std::string("--secure: ") + e.what());
  }
  if (cs.secure.role == "host") throw UsageError("--secure " + cs.secure.dir + " is a host's identity, not a client's");
}

}  // namespace kenka::cli
