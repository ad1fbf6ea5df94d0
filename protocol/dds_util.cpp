#include "protocol/dds_util.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "kenka/scenario.hpp"
#include "protocol/secure_mode.hpp"

namespace kenka::net {

dds_entity_t check(dds_entity_t rc, const std::string& what) {
  if (rc < 0) throw NetError(what + ": " + dds_strretcode(rc));
  return rc;
}

std::string use_loopback_config_unless_set() {
  const char* set = std::getenv("CYCLONEDDS_URI");
  if (set && *set) return std::string("CYCLONEDDS_URI=") + set;
  const std::string path = asset_dir() + "/dds/loopback.xml";
  if (std::FILE* f = std::fopen(path.c_str(), "r")) {
    std::fclose(f);
  } else {
    throw NetError("the DDS configuration " + path + " is missing (set KENKA_ASSETS or CYCLONEDDS_URI)");
  }
  const std::string uri = "file://" + path;
  ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  return "loopback only (" + path + ")";
}

dds_entity_t make_participant(int domain, const std::string& secure_dir) {
  if (domain < 0 || domain > 230) throw NetError("--domain must be 0 to 230, got " + std::to_string(domain));
  if (secure_dir.empty())
    return check(dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr),
                 "creating a DDS participant on domain " + std::to_string(domain));
  const SecureIdentity id = load_secure_identity(secure_dir);
  dds_qos_t* q = dds_create_qos();
  set_security(q, id);
  const dds_entity_t p = dds_create_participant(static_cast<dds_domainid_t>(domain), q, nullptr);
  dds_delete_qos(q);
  return check(p, "creating a secure DDS participant on domain " + std::to_string(domain) + " with " + secure_dir +
                      " (its certificate, key and signed documents: are they from one authority, and in date?)");
}

EntityScope::~EntityScope() {
  // Readers and writers first (with their publishers and subscribers), then the topics they used.
  for (auto it = groups_.rbegin(); it != groups_.rend(); ++it) dds_delete(*it);
  for (auto it = topics_.rbegin(); it != topics_.rend(); ++it) dds_delete(*it);
}

dds_entity_t EntityScope::publisher() {
  if (pub_ == 0)
    groups_.push_back(pub_ = check(dds_create_publisher(participant_, nullptr, nullptr), "creating a publisher"));
  return pub_;
}

dds_entity_t EntityScope::subscriber() {
  if (sub_ == 0)
    groups_.push_back(sub_ = check(dds_create_subscriber(participant_, nullptr, nullptr), "creating a subscriber"));
  return sub_;
}

dds_entity_t EntityScope::publisher_in(const std::string& partition) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition1(q, partition.c_str());
  const dds_entity_t e = dds_create_publisher(participant_, q, nullptr);
  dds_delete_qos(q);
  groups_.push_back(check(e, "creating a publisher in partition " + partition));
  return e;
}

dds_entity_t EntityScope::subscriber_in(const std::string& partition) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition1(q, partition.c_str());
  const dds_entity_t e = dds_create_subscriber(participant_, q, nullptr);
  dds_delete_qos(q);
  groups_.push_back(check(e, "creating a subscriber in partition " + partition));
  return e;
}

dds_entity_t EntityScope::adopt(dds_entity_t topic) {
  topics_.push_back(topic);
  return topic;
}

std::string guid_text(const dds_guid_t& g) {
  char out[2 * 16 + 1];
  for (int i = 0; i < 16; ++i) std::snprintf(out + 2 * i, 3, "%02x", g.v[i]);
  return out;
}

bool same_guid(const dds_guid_t& a, const dds_guid_t& b) {
  return std::memcmp(a.v, b.v, 16) == 0;
}

bool writer_participant(dds_entity_t reader, dds_instance_handle_t publication, dds_guid_t& out) {
  dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, publication);
  if (!e) return false;
  out = e->participant_key;
  dds_builtintopic_free_endpoint(e);
  return true;
}

}  // namespace kenka::net
