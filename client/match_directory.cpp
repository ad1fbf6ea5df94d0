#include "client/match_directory.hpp"

#include <algorithm>
#include <cstring>

#include "protocol/dds_util.hpp"
#include "protocol/topics.hpp"
#include "protocol/wire_auth.hpp"

namespace kenka::client {

const char* ListedMatch::phase_name() const {
  return net::phase_name(phase);
}

double ListedMatch::time_left_s() const {
  if (phase == kenka_net_LOBBY) return start_in_s;
  if (phase == kenka_net_RUNNING) return std::max(0.0, match_s - played_s - age_s);
  return 0.0;
}

MatchDirectory::MatchDirectory(dds_entity_t participant) {
  const net::Topics topics = net::make_topics(participant, false);
  ann_r_ = net::make_reader(participant, topics.announcement, net::QosKind::Announcement);
  part_r_ = net::check(dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
                       "reading the participants' discovery data");
}

void MatchDirectory::poll() {
  void* samples[32] = {nullptr};
  dds_sample_info_t infos[32];
  // The participants first: a new host's name before its announcement is shown.
  for (;;) {
    const dds_return_t n = dds_take(part_r_, samples, infos, 32, 32);
    if (n <= 0) break;
    for (int k = 0; k < n; ++k) {
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[k]);
      const std::string guid = net::guid_text(p->key);
      if (!infos[k].valid_data) {
        if (infos[k].instance_state != DDS_IST_ALIVE) hosts_.erase(guid);
        continue;
      }
      if (hosts_.size() >= 4096 && !hosts_.count(guid)) continue;
      Host h;
      char* v = nullptr;
      if (p->qos && dds_qget_prop(p->qos, "__Hostname", &v)) {
        h.name = v;
        dds_free(v);
      }
      v = nullptr;
      if (p->qos && dds_qget_prop(p->qos, "__NetworkAddresses", &v)) {
        h.addresses = v;
        dds_free(v);
      }
      hosts_[guid] = h;
    }
    dds_return_loan(part_r_, samples, n);
  }
  for (;;) {
    const dds_return_t n = dds_take(ann_r_, samples, infos, 32, 32);
    if (n <= 0) break;
    for (int k = 0; k < n; ++k) {
      if (!infos[k].valid_data) {
        if (infos[k].instance_state != DDS_IST_ALIVE) entries_.erase(infos[k].instance_handle);
        continue;
      }
      const auto& a = *static_cast<const kenka_net_Announcement*>(samples[k]);
      const net::PublicKey sign = net::key_of(a.host_sign_key);
      if (a.protocol == kenka_net_kProtocolVersion && !net::authentic(a, sign, scratch_)) {
        ++unsigned_;
        continue;
      }
      if (entries_.size() >= 4096 && !entries_.count(infos[k].instance_handle)) continue;
      Entry& e = entries_[infos[k].instance_handle];
      ListedMatch& m = e.m;
      m.id = net::printable_text(a.match_id);
      m.protocol = a.protocol;
      m.host_key = net::fingerprint(sign);
      if (a.protocol == kenka_net_kProtocolVersion) {
        m.label = net::printable_text(a.label);
        m.arena = net::printable_text(a.arena);
        m.phase = a.phase;
        m.slots = a.slots;
        m.free_slots = std::min<int>(a.free_slots, a.slots);
        m.match_s = a.match_s;
        m.played_s = a.tick_hz > 0 ? static_cast<double>(a.tick) / a.tick_hz : 0.0;
        m.start_in_s = a.start_in_s;
        m.humans = m.bots = 0;
        for (std::uint32_t i = 0; i < a.players._length; ++i) {
          const kenka_net_SlotInfo& s = a.players._buffer[i];
          if (s.name[0] == '\0') continue;
          (s.bot ? m.bots : m.humans) += 1;
        }
      }
      dds_guid_t g;
      if (net::writer_participant(ann_r_, infos[k].publication_handle, g)) m.participant = net::guid_text(g);
      e.written_ns = infos[k].source_timestamp;
    }
    dds_return_loan(ann_r_, samples, n);
  }
}

std::vector<ListedMatch> MatchDirectory::matches() const {
  std::vector<ListedMatch> out;
  const dds_time_t now = dds_time();
  for (const auto& [h, e] : entries_) {
    ListedMatch m = e.m;
    m.age_s = std::max(0.0, static_cast<double>(now - e.written_ns) * 1e-9);
    // A started lobby's wait counts down from when it was written.
    if (m.phase == kenka_net_LOBBY && m.start_in_s > 0.0) m.start_in_s = std::max(0.0, m.start_in_s - m.age_s);
    if (auto it = hosts_.find(m.participant); it != hosts_.end()) {
      m.host_name = it->second.name;
      m.host_address = it->second.addresses;
    }
    out.push_back(m);
  }
  std::sort(out.begin(), out.end(), [](const ListedMatch& a, const ListedMatch& b) {
    return a.id != b.id ? a.id < b.id : a.participant < b.participant;
  });
  return out;
}

const ListedMatch* soonest_free(const std::vector<ListedMatch>& matches, const std::string& label) {
  const ListedMatch* best = nullptr;
  // Smaller is sooner: running 0, a lobby by its start, a lobby that waits to fill after them all.
  const auto rank = [](const ListedMatch& m) {
    if (m.phase == kenka_net_RUNNING) return std::make_pair(0.0, 0);
    if (m.start_in_s >= 0.0) return std::make_pair(1.0 + m.start_in_s, 0);
    return std::make_pair(1e9, m.free_slots);
  };
  for (const ListedMatch& m : matches) {
    if (m.protocol != kenka_net_kProtocolVersion || m.free_slots <= 0) continue;
    if (m.phase != kenka_net_LOBBY && m.phase != kenka_net_RUNNING) continue;
    if (!label.empty() && m.label != label) continue;
    if (!best || rank(m) < rank(*best) || (rank(m) == rank(*best) && m.id < best->id)) best = &m;
  }
  return best;
}

}  // namespace kenka::client
