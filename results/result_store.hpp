// Where finished matches and ratings are kept (issue #36): SQLite by default, embedded, at
// $XDG_DATA_HOME/kenka/results.sqlite; one schema with numbered migrations, applied when the
// store is opened. A match is written in one transaction with its players' new Glicko-2
// ratings, once: a second write of the same match id changes nothing.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "results/match_result.hpp"

namespace kenka::results {

// The store could not be opened, read or written (down, locked, not a kenka store, a disk
// full); the message names the store and why.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RatingRow {
  std::string player;  // the identity rated (PlayerResult::identity)
  std::string name;    // the name it last played under
  double rating = 0.0, deviation = 0.0, volatility = 0.0;
  int matches = 0;
};

class ResultStore {
 public:
  virtual ~ResultStore() = default;
  // The match and its players' ratings, in one transaction: true, or false where the store
  // has that match already (nothing changes). Throws StoreError.
  virtual bool write(const MatchResult& result) = 0;
  // The best `top` by rating.
  virtual std::vector<RatingRow> ratings(int top) = 0;
  // The newest first, ended at or after `since_unix_s`, with a player of that name where one
  // is given; at most `limit`.
  virtual std::vector<MatchResult> results(const std::string& player, std::int64_t since_unix_s, int limit) = 0;
  virtual std::optional<MatchResult> result(const std::string& match_id) = 0;
  // The schema's version after the migrations, and what the store is ("sqlite PATH").
  virtual int schema_version() = 0;
  virtual std::string describe() const = 0;
};

// The schema's migrations, in order: migration n takes a store from version n - 1 to n.
const std::vector<std::string>& migrations();

// $XDG_DATA_HOME/kenka/results.sqlite, else ~/.local/share/kenka/results.sqlite.
std::string default_store_path();
// A store by URL: empty for the default SQLite file, a path (or sqlite:PATH) for another,
// postgresql://... (libpq's URL) for a PostgreSQL database that many hosts share. Throws
// StoreError.
std::unique_ptr<ResultStore> open_store(const std::string& url);
std::unique_ptr<ResultStore> open_sqlite_store(const std::string& path);

}  // namespace kenka::results
