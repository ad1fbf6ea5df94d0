// The SQLite store (libsqlite3): one file, opened with a busy timeout so that a second writer
// waits its turn a while before the write fails to the spool.
#include <sqlite3.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>

#include "results/glicko2.hpp"
#include "results/result_store.hpp"

namespace kenka::results {

namespace {

// A statement, finalised when it goes.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& sql, const std::string& where) : db_(db), where_(where) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK) fail("preparing");
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& text(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& integer(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Stmt& real(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  // One row: true while there are rows.
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("running");
  }
  std::string col_text(int i) const {
    const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(s_, i));
    return t ? std::string(t, static_cast<std::size_t>(sqlite3_column_bytes(s_, i))) : std::string();
  }
  std::int64_t col_int(int i) const { return sqlite3_column_int64(s_, i); }
  double col_real(int i) const { return sqlite3_column_double(s_, i); }
  [[noreturn]] void fail(const char* what) const {
    throw StoreError(where_ + ": " + what + " a statement: " + sqlite3_errmsg(db_));
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
  std::string where_;
};

std::string now_text() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

class SqliteStore final : public ResultStore {
 public:
  explicit SqliteStore(const std::string& path) : path_(path), where_("the results store " + path) {
    std::error_code ec;
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOFOLLOW,
                        nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw StoreError(where_ + ": cannot be opened (" + why + ")");
    }
    sqlite3_busy_timeout(db_, 2000);  // a writer beside this one: wait for it, 2 s at most
    try {
      exec("PRAGMA foreign_keys = ON");
      migrate();
    } catch (...) {
      // No destructor runs for a constructor that throws.
      sqlite3_close(db_);
      db_ = nullptr;
      throw;
    }
  }
  ~SqliteStore() override { sqlite3_close(db_); }

  bool write(const MatchResult& r) override {
    exec("BEGIN IMMEDIATE");
    try {
      const bool written = write_in_transaction(r);
      exec(written ? "COMMIT" : "ROLLBACK");
      return written;
    } catch (...) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }

  std::vector<RatingRow> ratings(int top) override {
    Stmt q(db_,
           "SELECT player, name, rating, deviation, volatility, matches FROM ratings "
           "ORDER BY rating DESC, player LIMIT ?",
           where_);
    q.integer(1, top);
    std::vector<RatingRow> out;
    while (q.step())
      out.push_back(RatingRow{q.col_text(0), q.col_text(1), q.col_real(2), q.col_real(3), q.col_real(4),
                              static_cast<int>(q.col_int(5))});
    return out;
  }

  std::vector<MatchResult> results(const std::string& player, std::int64_t since, int limit) override {
    Stmt q(db_,
           "SELECT match_id FROM matches WHERE ended_unix_s >= ? AND (? = '' OR match_id IN "
           "(SELECT match_id FROM match_players WHERE name = ?)) ORDER BY ended_unix_s DESC, match_id LIMIT ?",
           where_);
    q.integer(1, since).text(2, player).text(3, player).integer(4, limit);
    std::vector<std::string> ids;
    while (q.step()) ids.push_back(q.col_text(0));
    std::vector<MatchResult> out;
    for (const std::string& id : ids)
      if (auto r = result(id)) out.push_back(*r);
    return out;
  }

  std::optional<MatchResult> result(const std::string& match_id) override {
    Stmt m(db_,
           "SELECT arena, label, started_unix_s, ended_unix_s, seconds, replay, state_hash, host_version "
           "FROM matches WHERE match_id = ?",
           where_);
    m.text(1, match_id);
    if (!m.step()) return std::nullopt;
    MatchResult r;
    r.match_id = match_id;
    r.arena = m.col_text(0);
    r.label = m.col_text(1);
    r.started_unix_s = m.col_int(2);
    r.ended_unix_s = m.col_int(3);
    r.seconds = m.col_real(4);
    r.replay = m.col_text(5);
    r.state_hash = m.col_text(6);
    r.host_version = m.col_text(7);
    Stmt p(db_, "SELECT name, key, bot, place, points FROM match_players WHERE match_id = ? ORDER BY seat", where_);
    p.text(1, match_id);
    while (p.step())
      r.players.push_back(
          PlayerResult{p.col_text(0), p.col_text(1), p.col_text(2), static_cast<int>(p.col_int(3)), p.col_real(4)});
    Stmt c(db_, "SELECT cutter, cut, at_s, height_m FROM cuts WHERE match_id = ? ORDER BY seq", where_);
    c.text(1, match_id);
    while (c.step())
      r.cuts.push_back(
          CutResult{static_cast<int>(c.col_int(0)), static_cast<int>(c.col_int(1)), c.col_real(2), c.col_real(3)});
    return r;
  }

  int schema_version() override {
    Stmt q(db_, "SELECT COALESCE(MAX(version), 0) FROM kenka_migrations", where_);
    q.step();
    return static_cast<int>(q.col_int(0));
  }

  std::string describe() const override { return "sqlite " + path_; }

 private:
  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string why = err ? err : sqlite3_errmsg(db_);
      sqlite3_free(err);
      throw StoreError(where_ + ": " + why);
    }
  }

  // The migrations it has not had, each in a transaction of its own with its number.
  void migrate() {
    exec("CREATE TABLE IF NOT EXISTS kenka_migrations (version INTEGER PRIMARY KEY, applied TEXT NOT NULL)");
    const int have = schema_version();
    const auto& all = migrations();
    if (have > static_cast<int>(all.size()))
      throw StoreError(where_ + ": its schema is version " + std::to_string(have) + ", newer than this kenka's " +
                       std::to_string(all.size()));
    for (int v = have + 1; v <= static_cast<int>(all.size()); ++v) {
      exec("BEGIN IMMEDIATE");
      try {
        exec(all[v - 1]);
        Stmt(db_, "INSERT INTO kenka_migrations (version, applied) VALUES (?, ?)", where_)
            .integer(1, v)
            .text(2, now_text())
            .step();
        exec("COMMIT");
      } catch (...) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
        throw;
      }
    }
  }

  bool write_in_transaction(const MatchResult& r) {
    {
      Stmt known(db_, "SELECT 1 FROM matches WHERE match_id = ?", where_);
      known.text(1, r.match_id);
      if (known.step()) return false;
    }
    Stmt(db_,
         "INSERT INTO matches (match_id, arena, label, started_unix_s, ended_unix_s, seconds, replay, state_hash, "
         "host_version) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
         where_)
        .text(1, r.match_id)
        .text(2, r.arena)
        .text(3, r.label)
        .integer(4, r.started_unix_s)
        .integer(5, r.ended_unix_s)
        .real(6, r.seconds)
        .text(7, r.replay)
        .text(8, r.state_hash)
        .text(9, r.host_version)
        .step();
    // The ratings before, the places, the ratings after: all from the ratings before.
    std::vector<Rating> before;
    std::vector<int> places;
    std::vector<int> played;
    for (const PlayerResult& p : r.players) {
      Stmt q(db_, "SELECT rating, deviation, volatility, matches FROM ratings WHERE player = ?", where_);
      q.text(1, p.identity());
      if (q.step()) {
        before.push_back(Rating{q.col_real(0), q.col_real(1), q.col_real(2)});
        played.push_back(static_cast<int>(q.col_int(3)));
      } else {
        before.emplace_back();
        played.push_back(0);
      }
      places.push_back(p.place);
    }
    const std::vector<Rating> after = rate_match(before, places);
    const std::string now = now_text();
    for (std::size_t i = 0; i < r.players.size(); ++i) {
      const PlayerResult& p = r.players[i];
      Stmt(db_,
           "INSERT INTO match_players (match_id, seat, player, name, key, bot, place, points, rating_before, "
           "rating_after) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
           where_)
          .text(1, r.match_id)
          .integer(2, static_cast<std::int64_t>(i))
          .text(3, p.identity())
          .text(4, p.name)
          .text(5, p.key)
          .text(6, p.bot)
          .integer(7, p.place)
          .real(8, p.points)
          .real(9, before[i].rating)
          .real(10, after[i].rating)
          .step();
      Stmt(db_,
           "INSERT INTO ratings (player, name, rating, deviation, volatility, matches, updated) "
           "VALUES (?, ?, ?, ?, ?, ?, ?) ON CONFLICT (player) DO UPDATE SET name = excluded.name, "
           "rating = excluded.rating, deviation = excluded.deviation, volatility = excluded.volatility, "
           "matches = excluded.matches, updated = excluded.updated",
           where_)
          .text(1, p.identity())
          .text(2, p.name)
          .real(3, after[i].rating)
          .real(4, after[i].deviation)
          .real(5, after[i].volatility)
          .integer(6, played[i] + 1)
          .text(7, now)
          .step();
    }
    for (std::size_t k = 0; k < r.cuts.size(); ++k) {
      const CutResult& c = r.cuts[k];
      Stmt(db_, "INSERT INTO cuts (match_id, seq, cutter, cut, at_s, height_m) VALUES (?, ?, ?, ?, ?, ?)", where_)
          .text(1, r.match_id)
          .integer(2, static_cast<std::int64_t>(k))
          .integer(3, c.cutter)
          .integer(4, c.cut)
          .real(5, c.at_s)
          .real(6, c.height_m)
          .step();
    }
    return true;
  }

  std::string path_, where_;
  sqlite3* db_ = nullptr;
};

}  // namespace

std::unique_ptr<ResultStore> open_sqlite_store(const std::string& path) {
  return std::make_unique<SqliteStore>(path);
}

}  // namespace kenka::results
