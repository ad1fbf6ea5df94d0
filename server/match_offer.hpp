// What a host offers: the match's arena, slots, bots, length, kites, line and wind, as `kenka
// host`'s flags give them and as each entry of `kenka serve`'s rotation does (issue #36). One
// place turns it into the match's config and holds every value to its range, so that a flag
// and a rotation entry mean the same and are refused for the same reasons.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "kenka/match.hpp"

namespace kenka::server {

// A value the offer cannot have: what() is "FIELD: why", FIELD as the flag and the rotation
// name it (without the flag's dashes).
class OfferError : public std::runtime_error {
 public:
  OfferError(std::string field, const std::string& why)
      : std::runtime_error(field + ": " + why), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

struct MatchOffer {
  std::string label;                   // what players filter on (kenka list --label), at most 32
  std::string arena = "meadow";        // an asset name or an .arena file
  int slots = 0;                       // 2..16; 0: the bots and one more, at least 2
  std::vector<std::string> bots;       // the host's own bots in the first slots
  std::vector<std::string> fill_bots;  // bots that take the free slots after `fill_after_s`
  double fill_after_s = 0.0;
  double seconds = 180.0;                       // the rules' clock
  std::vector<std::string> kites{"rectangle"};  // by slot, repeated as needed
  bool own_kites = true;                        // players may bring their own (join --kite)
  double line_m = 50.0;
  std::vector<double> manja{1.0};  // coating by slot, repeated
  double wind_m_s = 6.0, gusts = 0.1;
  std::uint64_t seed = 1;
  bool teams = false;
  double start_after_s = -1.0;  // -1: when every slot is taken
};

// Each value in its range, each bot a kind there is, each kite one a match allows (3 m, 1 kg,
// 64 outline points at most; kenka/design_rules.hpp) and the arena loaded: the match's config
// (dt as the rules' default; the host sets its tick). Throws OfferError, or AssetError from
// the arena's and kites' files.
MatchConfig offer_config(const MatchOffer& offer);

// A match id clients join by: `stem`-<4 hex digits> (random), within 32 characters.
std::string fresh_match_id(const std::string& stem);
// Empty, or why `id` cannot be one: letters, digits, '.', '_' and '-', not starting with '.',
// 1 to 32 characters.
std::string match_id_problem(const std::string& id);

}  // namespace kenka::server
