// The trust options every client command takes (issue #33): --host-key FP pins the host,
// --secure FOLDER turns on the secure mode with an identity folder of `kenka certs issue`.
#pragma once

#include "cli/args.hpp"
#include "client/match_client.hpp"

namespace kenka::cli {

// Throws UsageError naming the option: a fingerprint that is not one, a folder that is not an
// identity, or a host's identity given to a client.
void read_trust_options(const Args& a, client::ClientSettings& cs);

}  // namespace kenka::cli
