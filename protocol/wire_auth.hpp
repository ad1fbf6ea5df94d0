// The canonical bytes of each kenka sample that a signature or MAC covers (issue #33): every
// field in IDL order but the signature or MAC itself, little-endian at its IDL width (floats
// as their IEEE bits, booleans a byte, enums 4 bytes), strings and sequences as a 4-byte count
// and then their contents, after a tag naming the topic and the protocol version, so that a
// signature over one kind of sample never passes for another. docs/protocol.md spells it out
// for other implementations. The seal and check helpers fill or test the sample's own field.
#pragma once

#include <cstdint>
#include <string>

#include "protocol/kenka.h"
#include "protocol/keys.hpp"

namespace kenka::net {

// Each writes into `out` (cleared first): reused, it allocates only while it grows.
void canon(const kenka_net_Announcement& s, Bytes& out);
void canon(const kenka_net_JoinRequest& s, Bytes& out);
void canon(const kenka_net_JoinReply& s, Bytes& out);
void canon(const kenka_net_PlayerInput& s, Bytes& out);
void canon(const kenka_net_Snapshot& s, Bytes& out);
void canon(const kenka_net_MatchEvent& s, Bytes& out);
void canon(const kenka_net_KiteOffer& s, Bytes& out);
void canon(const kenka_net_KiteTexture& s, Bytes& out);
// The feed names no match (its partition does): the MAC covers the match id the same.
void canon(const kenka_net_HapticFeed& s, const std::string& match_id, Bytes& out);

// Signed by the host's (or, for a join request, the client's) Ed25519 key.
void seal(kenka_net_Announcement& s, const SigningKey& host, Bytes& scratch);
void seal(kenka_net_JoinRequest& s, const SigningKey& client, Bytes& scratch);
void seal(kenka_net_JoinReply& s, const SigningKey& host, Bytes& scratch);
void seal(kenka_net_MatchEvent& s, const SigningKey& host, Bytes& scratch);
bool authentic(const kenka_net_Announcement& s, const PublicKey& host, Bytes& scratch);
bool authentic(const kenka_net_JoinRequest& s, const PublicKey& client, Bytes& scratch);
bool authentic(const kenka_net_JoinReply& s, const PublicKey& host, Bytes& scratch);
bool authentic(const kenka_net_MatchEvent& s, const PublicKey& host, Bytes& scratch);
// A kite offer is signed by the key it is offered under (its own client_sign_key field), a
// kite's picture by the host's.
void seal(kenka_net_KiteOffer& s, const SigningKey& client, Bytes& scratch);
void seal(kenka_net_KiteTexture& s, const SigningKey& host, Bytes& scratch);
bool authentic(const kenka_net_KiteOffer& s, Bytes& scratch);
bool authentic(const kenka_net_KiteTexture& s, const PublicKey& host, Bytes& scratch);

// MACed under a session key (an input under the client's, a feed under the host's for that
// player).
void seal(kenka_net_PlayerInput& s, const SessionKey& key, Bytes& scratch);
void seal(kenka_net_HapticFeed& s, const std::string& match_id, const SessionKey& key, Bytes& scratch);
bool authentic(const kenka_net_PlayerInput& s, const SessionKey& key, Bytes& scratch);
bool authentic(const kenka_net_HapticFeed& s, const std::string& match_id, const SessionKey& key, Bytes& scratch);

// A snapshot's `auth`: in a player's stream a MAC under its session key (its first
// kStreamMacBytes), in the public stream the host's signature. `auth_storage` holds the bytes `s.auth` points to.
void seal_mac(kenka_net_Snapshot& s, const SessionKey& key, Bytes& scratch, Bytes& auth_storage);
void seal_signature(kenka_net_Snapshot& s, const SigningKey& host, Bytes& scratch, Bytes& auth_storage);
bool authentic_mac(const kenka_net_Snapshot& s, const SessionKey& key, Bytes& scratch);
bool authentic_signature(const kenka_net_Snapshot& s, const PublicKey& host, Bytes& scratch);

PublicKey key_of(const std::uint8_t (&field)[32]);
void put_key(std::uint8_t (&field)[32], const PublicKey& key);

}  // namespace kenka::net
