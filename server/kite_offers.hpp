// The players' own kites (issue #35): each client's offer of a design and its picture, taken
// from DDS every tick into a small store, and claimed by the join request that names it, which
// the host admits only when the kite is within the game's limits (kenka/design_rules.hpp) and
// the design loader takes it. Anyone may write offers: they are signed by the key they are
// offered under (the join request proves the same key), and at most kMaxOffers are kept.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <string>

#include "protocol/keys.hpp"

namespace kenka::server {

// What a player flies in place of its slot's kite.
struct OwnKite {
  std::string name;     // as offered (an asset's name); the match may suffix it where taken
  std::string design;   // the .kite text
  std::string picture;  // PNG bytes, or empty
};

// "" when the kite may fly in a match: a name that is an asset's, a design the loader takes
// within the game's limits (kenka/design_rules.hpp), and a picture, within its limits, exactly
// where the design names a texture. Else why not, in words a player reads.
std::string own_kite_problem(const OwnKite& kite);

struct OfferCounters {
  std::uint64_t offers = 0, forged = 0, malformed = 0, dropped = 0, claimed = 0, refused = 0;
};

class KiteOffers {
 public:
  static constexpr std::size_t kMaxOffers = 16;  // at most 16 MB held
  static constexpr double kOfferLife_s = 60.0;

  // The reader of `topic` (the offers) on `parent`, for match `match_id`'s offers only.
  void open(dds_entity_t parent, dds_entity_t topic, const std::string& match_id);
  // What came since the last call: each offer's signature checked, and kept by its key (a
  // newer offer of the same key replaces the older; the oldest goes when the store is full).
  void take(double now_s);
  // The kite that key `key` offered under `serial`: "" and `out` filled, or why not, in words a
  // player's client prints ("your kite: 3.40 m tall; a match allows at most 3 m").
  std::string claim(const net::PublicKey& key, std::uint64_t serial, OwnKite& out);
  const OfferCounters& counters() const { return counters_; }

 private:
  struct Held {
    std::uint64_t serial = 0;
    OwnKite kite;
    double at_s = 0.0;
  };
  std::string match_id_;
  dds_entity_t reader_ = 0;
  std::map<net::PublicKey, Held> held_;
  OfferCounters counters_;
  net::Bytes scratch_;
};

}  // namespace kenka::server
