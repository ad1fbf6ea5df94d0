#include "protocol/topics.hpp"

#include "protocol/dds_util.hpp"

namespace kenka::net {

std::string player_partition(const std::string& match_id, int player) {
  return "kenka." + match_id + ".player" + std::to_string(player);
}

dds_qos_t* make_qos(QosKind kind) {
  dds_qos_t* q = dds_create_qos();
  switch (kind) {
    case QosKind::Announcement:
      // A late client must find the matches: the last announcement of each stays with the writer.
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case QosKind::Join:
      // Every request and reply matters, once.
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
      break;
    case QosKind::JoinRequestReader:
      // The host's: every request once, but at most so many waiting (a flood beyond them waits
      // in its own writer, which reliability makes block, rather than in the host's memory).
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
      dds_qset_resource_limits(q, 4096, 4, 4096);
      break;
    case QosKind::InputWriter:
      // Fresh beats complete: a lost sample is covered by the frames the next one repeats. The
      // lease lets the host notice a client that died.
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(1));
      break;
    case QosKind::InputReader:
      // Keep all until the tick takes them: a flood on one player's key must not push out the
      // real client's samples (keep-last would keep only the flood's newest).
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
      dds_qset_resource_limits(q, 16384, 64, 4096);
      dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(1));
      break;
    case QosKind::Snapshot:
      // Only the newest world matters.
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case QosKind::Event:
      // Every event, in order, also for a client that joins late.
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
      dds_qset_destination_order(q, DDS_DESTINATIONORDER_BY_SOURCE_TIMESTAMP);
      break;
    case QosKind::Haptic:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case QosKind::KiteOffer:
      // A client's one offer, whole, once (its join request follows it when the host has it).
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case QosKind::KiteOfferReader:
      // The host's: an offer is up to 1 MB, and anyone may write them, so at most 8 wait here
      // (8 MB; the host takes them every tick into a store as small). Beyond that a writer's
      // reliable offers wait in the writer, as a flood of join requests does.
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_resource_limits(q, 8, 8, 1);
      break;
    case QosKind::KiteTexture:
      // A kite's picture, sent once and kept for a client that comes later; the snapshots'
      // budget never carries it.
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
  }
  return q;
}

namespace {

// The descriptor without its XTypes type information (issue #33): a peer whose type differs in
// a detail Debian's Cyclone DDS 0.10.2 mis-parses (a `uint8` where the IDL says `octet`) made
// the host fetch that peer's type object to check assignability, and crash parsing it
// (cyclonedds#1554). Without type information on our side, endpoints match by type name and the
// peer's type is never looked up; samples are still checked against our own type as they are
// deserialised, and the decoders check every value.
dds_topic_descriptor_t without_type_information(const dds_topic_descriptor_t& d) {
  return dds_topic_descriptor_t{
      d.m_size,     d.m_align,    d.m_flagset & ~static_cast<std::uint32_t>(DDS_TOPIC_XTYPES_METADATA),
      d.m_nkeys,    d.m_typename, d.m_keys,
      d.m_nops,     d.m_ops,      d.m_meta,
      {nullptr, 0}, {nullptr, 0}, d.restrict_data_representation};
}

}  // namespace

const char* phase_name(kenka_net_MatchPhase phase) {
  switch (phase) {
    case kenka_net_LOBBY:
      return "lobby";
    case kenka_net_RUNNING:
      return "running";
    case kenka_net_OVER:
      return "over";
    case kenka_net_CLOSING:
      return "closing";
  }
  return "?";
}

Topics make_topics(dds_entity_t p, bool input) {
  Topics t;
  auto topic = [&](const dds_topic_descriptor_t* d, const char* name) {
    // Cyclone copies what it needs of the descriptor when it makes the topic.
    const dds_topic_descriptor_t plain = without_type_information(*d);
    return check(dds_create_topic(p, &plain, name, nullptr, nullptr), std::string("creating topic ") + name);
  };
  t.announcement = topic(&kenka_net_Announcement_desc, kAnnouncementTopic);
  t.join_request = topic(&kenka_net_JoinRequest_desc, kJoinRequestTopic);
  t.join_reply = topic(&kenka_net_JoinReply_desc, kJoinReplyTopic);
  if (input) t.input = topic(&kenka_net_PlayerInput_desc, kInputTopic);
  t.snapshot = topic(&kenka_net_Snapshot_desc, kSnapshotTopic);
  t.event = topic(&kenka_net_MatchEvent_desc, kEventTopic);
  t.haptic = topic(&kenka_net_HapticFeed_desc, kHapticTopic);
  if (input) t.kite_offer = topic(&kenka_net_KiteOffer_desc, kKiteOfferTopic);
  t.kite_texture = topic(&kenka_net_KiteTexture_desc, kKiteTextureTopic);
  return t;
}

dds_entity_t make_reader(dds_entity_t parent, dds_entity_t topic, QosKind kind, const dds_listener_t* listener) {
  dds_qos_t* q = make_qos(kind);
  const dds_entity_t r = dds_create_reader(parent, topic, q, listener);
  dds_delete_qos(q);
  return check(r, "creating a reader");
}

dds_entity_t make_writer(dds_entity_t parent, dds_entity_t topic, QosKind kind) {
  dds_qos_t* q = make_qos(kind);
  const dds_entity_t w = dds_create_writer(parent, topic, q, nullptr);
  dds_delete_qos(q);
  return check(w, "creating a writer");
}

}  // namespace kenka::net
