// The results store over any SQL connection (sql_connection.hpp): the migrations, a match and
// its ratings in one transaction, and the queries that read them back.
#include <ctime>

#include "results/glicko2.hpp"
#include "results/sql_connection.hpp"

namespace kenka::results {

namespace {

std::string now_text() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

class SqlStore final : public ResultStore {
 public:
  explicit SqlStore(std::unique_ptr<SqlConnection> db) : db_(std::move(db)) { migrate(); }

  bool write(const MatchResult& r) override {
    db_->begin();
    try {
      const bool written = write_in_transaction(r);
      if (written) {
        db_->commit();
      } else {
        db_->rollback();
      }
      return written;
    } catch (...) {
      db_->rollback();
      throw;
    }
  }

  std::vector<RatingRow> ratings(int top) override {
    auto q = db_->query(
        "SELECT player, name, rating, deviation, volatility, matches FROM ratings ORDER BY rating DESC, player LIMIT ?",
        {std::int64_t{top}});
    std::vector<RatingRow> out;
    while (q->next())
      out.push_back(
          RatingRow{q->text(0), q->text(1), q->real(2), q->real(3), q->real(4), static_cast<int>(q->integer(5))});
    return out;
  }

  std::vector<MatchResult> results(const std::string& player, std::int64_t since, int limit) override {
    auto q = db_->query(
        "SELECT match_id FROM matches WHERE ended_unix_s >= ? AND (? = '' OR match_id IN "
        "(SELECT match_id FROM match_players WHERE name = ?)) ORDER BY ended_unix_s DESC, match_id LIMIT ?",
        {since, player, player, std::int64_t{limit}});
    std::vector<std::string> ids;
    while (q->next()) ids.push_back(q->text(0));
    std::vector<MatchResult> out;
    for (const std::string& id : ids)
      if (auto r = result(id)) out.push_back(*r);
    return out;
  }

  std::optional<MatchResult> result(const std::string& match_id) override {
    auto m = db_->query(
        "SELECT arena, label, started_unix_s, ended_unix_s, seconds, replay, state_hash, host_version "
        "FROM matches WHERE match_id = ?",
        {match_id});
    if (!m->next()) return std::nullopt;
    MatchResult r;
    r.match_id = match_id;
    r.arena = m->text(0);
    r.label = m->text(1);
    r.started_unix_s = m->integer(2);
    r.ended_unix_s = m->integer(3);
    r.seconds = m->real(4);
    r.replay = m->text(5);
    r.state_hash = m->text(6);
    r.host_version = m->text(7);
    auto p = db_->query("SELECT name, key, bot, place, points FROM match_players WHERE match_id = ? ORDER BY seat",
                        {match_id});
    while (p->next())
      r.players.push_back(
          PlayerResult{p->text(0), p->text(1), p->text(2), static_cast<int>(p->integer(3)), p->real(4)});
    auto c = db_->query("SELECT cutter, cut, at_s, height_m FROM cuts WHERE match_id = ? ORDER BY seq", {match_id});
    while (c->next())
      r.cuts.push_back(
          CutResult{static_cast<int>(c->integer(0)), static_cast<int>(c->integer(1)), c->real(2), c->real(3)});
    return r;
  }

  int schema_version() override {
    auto q = db_->query("SELECT COALESCE(MAX(version), 0) FROM kenka_migrations", {});
    q->next();
    return static_cast<int>(q->integer(0));
  }

  std::string describe() const override { return db_->describe(); }

 private:
  // The migrations it has not had, in one transaction with their numbers (both databases make
  // tables transactionally); the writers' lock keeps two hosts that start at once from both
  // applying them.
  void migrate() {
    db_->begin();
    try {
      db_->exec("CREATE TABLE IF NOT EXISTS kenka_migrations (version INTEGER PRIMARY KEY, applied TEXT NOT NULL)");
      const int have = schema_version();
      const auto& all = migrations();
      if (have > static_cast<int>(all.size()))
        throw StoreError("the results store " + db_->describe() + ": its schema is version " + std::to_string(have) +
                         ", newer than this kenka's " + std::to_string(all.size()));
      for (int v = have + 1; v <= static_cast<int>(all.size()); ++v) {
        db_->exec(all[v - 1]);
        db_->query("INSERT INTO kenka_migrations (version, applied) VALUES (?, ?)", {std::int64_t{v}, now_text()});
      }
      db_->commit();
    } catch (...) {
      db_->rollback();
      throw;
    }
  }

  bool write_in_transaction(const MatchResult& r) {
    if (db_->query("SELECT 1 FROM matches WHERE match_id = ?", {r.match_id})->next()) return false;
    db_->query(
        "INSERT INTO matches (match_id, arena, label, started_unix_s, ended_unix_s, seconds, replay, state_hash, "
        "host_version) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
        {r.match_id, r.arena, r.label, r.started_unix_s, r.ended_unix_s, r.seconds, r.replay, r.state_hash,
         r.host_version});
    // The ratings before, the places, the ratings after: all from the ratings before.
    std::vector<Rating> before;
    std::vector<int> places, played;
    for (const PlayerResult& p : r.players) {
      auto q =
          db_->query("SELECT rating, deviation, volatility, matches FROM ratings WHERE player = ?", {p.identity()});
      if (q->next()) {
        before.push_back(Rating{q->real(0), q->real(1), q->real(2)});
        played.push_back(static_cast<int>(q->integer(3)));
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
      db_->query(
          "INSERT INTO match_players (match_id, seat, player, name, key, bot, place, points, rating_before, "
          "rating_after) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
          {r.match_id, static_cast<std::int64_t>(i), p.identity(), p.name, p.key, p.bot, std::int64_t{p.place},
           p.points, before[i].rating, after[i].rating});
      db_->query(
          "INSERT INTO ratings (player, name, rating, deviation, volatility, matches, updated) "
          "VALUES (?, ?, ?, ?, ?, ?, ?) ON CONFLICT (player) DO UPDATE SET name = excluded.name, "
          "rating = excluded.rating, deviation = excluded.deviation, volatility = excluded.volatility, "
          "matches = excluded.matches, updated = excluded.updated",
          {p.identity(), p.name, after[i].rating, after[i].deviation, after[i].volatility, std::int64_t{played[i] + 1},
           now});
    }
    for (std::size_t k = 0; k < r.cuts.size(); ++k) {
      const CutResult& c = r.cuts[k];
      db_->query(
          "INSERT INTO cuts (match_id, seq, cutter, cut, at_s, height_m) VALUES (?, ?, ?, ?, ?, ?)",
          {r.match_id, static_cast<std::int64_t>(k), std::int64_t{c.cutter}, std::int64_t{c.cut}, c.at_s, c.height_m});
    }
    return true;
  }

  std::unique_ptr<SqlConnection> db_;
};

}  // namespace

std::unique_ptr<ResultStore> sql_store(std::unique_ptr<SqlConnection> db) {
  return std::make_unique<SqlStore>(std::move(db));
}

}  // namespace kenka::results
