// The protocol's topics on one participant, each with the QoS docs/protocol.md gives and why.
#pragma once

#include <dds/dds.h>

#include <string>

#include "protocol/kenka.h"

namespace kenka::net {

// Topic names (DDS names; the types are those of protocol/kenka.idl).
constexpr const char* kAnnouncementTopic = "kenka_announcement";
constexpr const char* kJoinRequestTopic = "kenka_join_request";
constexpr const char* kJoinReplyTopic = "kenka_join_reply";
constexpr const char* kInputTopic = "kenka_input";
constexpr const char* kSnapshotTopic = "kenka_snapshot";
constexpr const char* kEventTopic = "kenka_event";
constexpr const char* kHapticTopic = "kenka_haptic";
constexpr const char* kKiteOfferTopic = "kenka_kite_offer";
constexpr const char* kKiteTextureTopic = "kenka_kite_texture";

// The partition that carries one player's own stream, its snapshots and haptic feed (only that
// player's client reads it).
std::string player_partition(const std::string& match_id, int player);

// A phase as people and /metrics read it: "lobby", "running", "over" or "closing".
const char* phase_name(kenka_net_MatchPhase phase);

// How long an input writer may go quiet before the host counts its player as gone.
constexpr double kInputLivelinessLease_s = 1.0;

enum class QosKind {
  Announcement,
  Join,
  JoinRequestReader,
  InputWriter,
  InputReader,
  Snapshot,
  Event,
  Haptic,
  KiteOffer,
  KiteOfferReader,
  KiteTexture
};
// A new QoS object (dds_delete_qos it).
dds_qos_t* make_qos(QosKind kind);

struct Topics {
  dds_entity_t announcement = 0, join_request = 0, join_reply = 0, input = 0, snapshot = 0, event = 0, haptic = 0,
               kite_offer = 0, kite_texture = 0;
};
// Creates (or finds) every topic on `participant`; without `input`, all but the input and kite
// offer topics (a spectator's: in the secure mode its permissions name neither, and DDS Security
// refuses to create a topic a participant may neither write nor read).
Topics make_topics(dds_entity_t participant, bool input = true);

// A reader or writer of `topic` with the QoS of `kind`, on `parent` (participant, subscriber or
// publisher).
dds_entity_t make_reader(dds_entity_t parent, dds_entity_t topic, QosKind kind,
                         const dds_listener_t* listener = nullptr);
dds_entity_t make_writer(dds_entity_t parent, dds_entity_t topic, QosKind kind);

}  // namespace kenka::net
