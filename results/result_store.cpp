#include "results/result_store.hpp"

#include <cstdlib>

#include "results/sql_connection.hpp"

namespace kenka::results {

const std::vector<std::string>& migrations() {
  // One schema for SQLite and PostgreSQL: types both read the same (TEXT, BIGINT, DOUBLE
  // PRECISION), keys both enforce.
  static const std::vector<std::string> all = {
      // 1: matches, their players with the ratings they had and got, their cuts; the ratings.
      "CREATE TABLE matches (match_id TEXT PRIMARY KEY, arena TEXT NOT NULL, label TEXT NOT NULL, "
      "started_unix_s BIGINT NOT NULL, ended_unix_s BIGINT NOT NULL, seconds DOUBLE PRECISION NOT NULL, "
      "replay TEXT NOT NULL, state_hash TEXT NOT NULL, host_version TEXT NOT NULL);"
      "CREATE INDEX matches_by_end ON matches (ended_unix_s);"
      "CREATE TABLE match_players (match_id TEXT NOT NULL REFERENCES matches (match_id), seat BIGINT NOT NULL, "
      "player TEXT NOT NULL, name TEXT NOT NULL, key TEXT NOT NULL, bot TEXT NOT NULL, place BIGINT NOT NULL, "
      "points DOUBLE PRECISION NOT NULL, rating_before DOUBLE PRECISION NOT NULL, "
      "rating_after DOUBLE PRECISION NOT NULL, PRIMARY KEY (match_id, seat));"
      "CREATE INDEX match_players_by_name ON match_players (name);"
      "CREATE TABLE cuts (match_id TEXT NOT NULL REFERENCES matches (match_id), seq BIGINT NOT NULL, "
      "cutter BIGINT NOT NULL, cut BIGINT NOT NULL, at_s DOUBLE PRECISION NOT NULL, "
      "height_m DOUBLE PRECISION NOT NULL, PRIMARY KEY (match_id, seq));"
      "CREATE TABLE ratings (player TEXT PRIMARY KEY, name TEXT NOT NULL, rating DOUBLE PRECISION NOT NULL, "
      "deviation DOUBLE PRECISION NOT NULL, volatility DOUBLE PRECISION NOT NULL, matches BIGINT NOT NULL, "
      "updated TEXT NOT NULL);",
  };
  return all;
}

std::string default_store_path() {
  if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x == '/') return std::string(x) + "/kenka/results.sqlite";
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : ".") + "/.local/share/kenka/results.sqlite";
}

std::unique_ptr<ResultStore> open_store(const std::string& url) {
  if (url.rfind("postgresql://", 0) == 0 || url.rfind("postgres://", 0) == 0)
    return sql_store(postgres_connection(url));
  if (url.empty()) return open_sqlite_store(default_store_path());
  if (url.rfind("sqlite:", 0) == 0) return open_sqlite_store(url.substr(7));
  return open_sqlite_store(url);
}

}  // namespace kenka::results
