// Small helpers over Cyclone DDS's C API: errors as exceptions, owned entities, the loopback
// configuration, GUIDs as text.
#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace kenka::net {

// A DDS call that failed, or a protocol rule broken by a peer; the message names both.
class NetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Returns rc, or throws NetError naming `what` and DDS's reason when rc < 0.
dds_entity_t check(dds_entity_t rc, const std::string& what);

// Points CYCLONEDDS_URI at the project's loopback-only configuration (assets/dds/loopback.xml)
// unless the user has set one; returns the configuration in use, for the log.
std::string use_loopback_config_unless_set();

// A participant on `domain` (0..230: each id takes its own UDP ports); with `secure_dir` (an
// identity folder of `kenka certs issue`), one that speaks DDS Security (secure_mode.hpp).
dds_entity_t make_participant(int domain, const std::string& secure_dir = std::string());

// Deletes the entity (and its children) when it goes out of scope.
class Owned {
 public:
  Owned() = default;
  explicit Owned(dds_entity_t e) : e_(e) {}
  ~Owned() { reset(); }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  Owned(Owned&& o) noexcept : e_(o.e_) { o.e_ = 0; }
  Owned& operator=(Owned&& o) noexcept {
    if (this != &o) {
      reset();
      e_ = o.e_;
      o.e_ = 0;
    }
    return *this;
  }
  void reset() {
    if (e_ > 0) dds_delete(e_);
    e_ = 0;
  }
  dds_entity_t get() const { return e_; }

 private:
  dds_entity_t e_ = 0;
};

// What one match makes on a participant that others may share (kenka serve runs many matches on
// one): its topics (each its own entity, so that its topic filters are its own) and its
// publishers and subscribers, with every reader and writer made on them. Deleting a topic does
// not delete its readers and writers, and a reader or writer made on the participant itself
// lands in the participant's shared implicit publisher or subscriber; so a match makes its
// readers and writers only on the publishers and subscribers its scope gives, and the scope
// deletes those before the topics.
class EntityScope {
 public:
  explicit EntityScope(dds_entity_t participant) : participant_(participant) {}
  ~EntityScope();
  EntityScope(const EntityScope&) = delete;
  EntityScope& operator=(const EntityScope&) = delete;
  dds_entity_t participant() const { return participant_; }
  // The scope's own publisher and subscriber in the default partition (made on first use).
  dds_entity_t publisher();
  dds_entity_t subscriber();
  // New ones in `partition`, owned by the scope.
  dds_entity_t publisher_in(const std::string& partition);
  dds_entity_t subscriber_in(const std::string& partition);
  // An entity the scope deletes after its publishers and subscribers (a topic).
  dds_entity_t adopt(dds_entity_t topic);

 private:
  dds_entity_t participant_;
  dds_entity_t pub_ = 0, sub_ = 0;
  std::vector<dds_entity_t> groups_, topics_;
};

std::string guid_text(const dds_guid_t& g);
bool same_guid(const dds_guid_t& a, const dds_guid_t& b);

// The participant that owns the remote writer `publication` matched by `reader`; false when it
// is no longer known.
bool writer_participant(dds_entity_t reader, dds_instance_handle_t publication, dds_guid_t& out);

// Copies `text` into a bounded IDL string (char[N + 1]), cut to fit.
template <std::size_t N>
void put(char (&dst)[N], const std::string& text) {
  const std::size_t n = text.size() < N - 1 ? text.size() : N - 1;
  text.copy(dst, n);
  dst[n] = '\0';
}

// A bounded IDL string from a peer as text to show: up to its bound or its NUL, with every byte
// outside printable ASCII made '?', so that a stranger's string cannot drive a terminal.
template <std::size_t N>
std::string printable_text(const char (&src)[N]) {
  std::string out;
  for (std::size_t i = 0; i < N && src[i] != '\0'; ++i) out += (src[i] >= 0x20 && src[i] < 0x7f) ? src[i] : '?';
  return out;
}

}  // namespace kenka::net
