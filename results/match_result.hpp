// A finished match as the results store keeps it (issue #36): who played, their places,
// points and cuts, the replay and its final state hash, and the host that ran it. The same
// record goes to SQLite or PostgreSQL, or waits in the spool as JSON.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace kenka::results {

struct PlayerResult {
  std::string name;
  std::string key;  // the identity key's fingerprint where the player gave one; empty for a bot
  std::string bot;  // the host's bot kind ("flier", ...), or empty for a person
  int place = 0;    // 1 the best; equal points share a place
  double points = 0.0;
  // Who is rated: a person by their key (or, with none, their name), a bot by its kind, so
  // that a bot's strength is known whatever it is called.
  std::string identity() const;
};

struct CutResult {
  int cutter = -1, cut = -1;  // seats
  double at_s = 0.0, height_m = 0.0;
};

struct MatchResult {
  // Unique: a result is written once by it. The match's id and the host's run (its
  // incarnation), "meadow-3f2a/9c01e4d2a1b2c3d4", since a host's ids come round again.
  std::string match_id;
  std::string arena, label;
  std::int64_t started_unix_s = 0, ended_unix_s = 0;
  double seconds = 0.0;               // of match time
  std::vector<PlayerResult> players;  // by seat
  std::vector<CutResult> cuts;
  std::string replay;      // its path, or empty where none was written
  std::string state_hash;  // the final state's, hex
  std::string host_version;
};

// Places from points: the most points first, equal points the same place (1, 2, 2, 4).
std::vector<int> places_of(const std::vector<double>& points);

nlohmann::json to_json(const MatchResult& r);
// Throws std::invalid_argument naming the field that is missing or wrong.
MatchResult result_from_json(const nlohmann::json& j);

}  // namespace kenka::results
