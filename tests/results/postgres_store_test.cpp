// The results store on a real PostgreSQL (issue #36, results/postgres_store.cpp): the server is
// Debian's `postgresql`, started by tests/results/postgres.sh in a folder of its own under a
// user that is not root, on a loopback port, which hands its URL over in KENKA_TEST_PG_URL. The
// same schema as SQLite's, its migrations once; a match written once with its ratings, read
// back field for field; two hosts writing at once lose no rating update (the advisory lock);
// a database that is not there is a StoreError that names it, never its password.
#include <gtest/gtest.h>
#include <libpq-fe.h>

#include <cstdlib>
#include <thread>

#include "results/glicko2.hpp"
#include "results/result_store.hpp"

namespace kenka::results {
namespace {

std::string url() {
  const char* u = std::getenv("KENKA_TEST_PG_URL");
  return u ? u : "";
}

// Statements run directly, to set the stage (libpq, as the store itself speaks).
void sql(const std::string& text) {
  PGconn* c = PQconnectdb(url().c_str());
  ASSERT_EQ(PQstatus(c), CONNECTION_OK) << PQerrorMessage(c);
  PGresult* r = PQexec(c, text.c_str());
  EXPECT_TRUE(PQresultStatus(r) == PGRES_COMMAND_OK || PQresultStatus(r) == PGRES_TUPLES_OK)
      << text << ": " << PQresultErrorMessage(r);
  PQclear(r);
  PQfinish(c);
}

void fresh_schema() {
  sql("DROP TABLE IF EXISTS cuts, match_players, ratings, matches, kenka_migrations CASCADE");
}

MatchResult match(const std::string& id, std::int64_t ended, const std::string& winner = "alice") {
  MatchResult r;
  r.match_id = id;
  r.arena = "meadow";
  r.label = "ranked";
  r.started_unix_s = ended - 180;
  r.ended_unix_s = ended;
  r.seconds = 180.0 / 7.0;  // not a round number: it must come back bit for bit
  const std::string loser = winner == "alice" ? "bob" : "alice";
  r.players = {PlayerResult{winner, "key-" + winner, "", 1, 30.1}, PlayerResult{loser, "key-" + loser, "", 2, 10.0},
               PlayerResult{"fighter 3", "", "fighter", 3, 0.0}};
  r.cuts = {CutResult{0, 1, 61.5, 22.0 / 3.0}, CutResult{0, 2, 90.25, 18.5}};
  r.replay = "/srv/kenka/" + id + ".kenkarpl";
  r.state_hash = "9c01e4d2a1b2c3d4";
  r.host_version = "kenka-0.1.0-test";
  return r;
}

class Postgres : public ::testing::Test {
 protected:
  void SetUp() override {
    if (url().empty()) GTEST_SKIP() << "no PostgreSQL: run through tests/results/postgres.sh (ctest results.postgres)";
    fresh_schema();
  }
};

TEST_F(Postgres, TheSchemaIsMadeByItsMigrationsOnce) {
  EXPECT_EQ(open_store(url())->schema_version(), static_cast<int>(migrations().size()));
  EXPECT_EQ(open_store(url())->schema_version(), static_cast<int>(migrations().size())) << "opened again";
  EXPECT_EQ(open_store(url())->describe().rfind("postgresql 127.0.0.1:", 0), 0u) << open_store(url())->describe();
  sql("INSERT INTO kenka_migrations VALUES (99, 'later')");
  try {
    open_store(url());
    ADD_FAILURE() << "a store of schema 99 was opened";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("its schema is version 99, newer than this kenka's"), std::string::npos);
  }
}

TEST_F(Postgres, AMatchIsWrittenOnceWithItsRatingsAndComesBackExactly) {
  auto store = open_store(url());
  const MatchResult m = match("meadow-3f2a/0001", 1'767'000'000);
  EXPECT_TRUE(store->write(m));
  const auto back = store->result(m.match_id);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(to_json(*back), to_json(m)) << "every field kept";
  EXPECT_EQ(back->seconds, m.seconds) << "a double, bit for bit";
  EXPECT_EQ(back->cuts[0].height_m, m.cuts[0].height_m);
  // Glicko-2's ratings from unrated players (results/glicko2.hpp), exactly as computed.
  const std::vector<Rating> want = rate_match({Rating{}, Rating{}, Rating{}}, {1, 2, 3});
  const std::vector<RatingRow> top = store->ratings(10);
  ASSERT_EQ(top.size(), 3u);
  EXPECT_EQ(top[0].player, "key:key-alice");
  EXPECT_EQ(top[0].rating, want[0].rating);
  EXPECT_EQ(top[0].deviation, want[0].deviation);
  EXPECT_EQ(top[0].volatility, want[0].volatility);
  EXPECT_EQ(top[2].player, "bot:fighter");
  EXPECT_FALSE(store->write(m)) << "the same match again";
  EXPECT_EQ(store->ratings(10)[0].matches, 1);
  EXPECT_TRUE(store->write(match("meadow-3f2a/0002", 1'767'000'600, "bob")));
  EXPECT_EQ(store->results("", 0, 10).size(), 2u);
  EXPECT_EQ(store->results("bob", 1'767'000'300, 10).size(), 1u);
  EXPECT_EQ(store->results("", 0, 10)[0].match_id, "meadow-3f2a/0002") << "newest first";
}

TEST_F(Postgres, TwoHostsWritingAtOnceLoseNoRatingUpdate) {
  open_store(url());  // the schema, once
  constexpr int kEach = 15;
  auto host = [](int h) {
    auto store = open_store(url());
    for (int i = 0; i < kEach; ++i)
      store->write(
          match("host" + std::to_string(h) + "/" + std::to_string(i), 1'767'000'000 + i, i % 2 ? "bob" : "alice"));
  };
  std::thread a(host, 1), b(host, 2);
  a.join();
  b.join();
  auto store = open_store(url());
  EXPECT_EQ(store->results("", 0, 1000).size(), 2u * kEach);
  for (const RatingRow& r : store->ratings(10)) EXPECT_EQ(r.matches, 2 * kEach) << r.player << ": an update was lost";
}

TEST_F(Postgres, AStoreThatIsNotThereIsNamedWithoutItsPassword) {
  try {
    open_store("postgresql://kenka:s3cret@127.0.0.1:1/kenka");
    ADD_FAILURE() << "connected to port 1";
  } catch (const StoreError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("postgresql://kenka:***@127.0.0.1:1/kenka: cannot connect"), std::string::npos) << what;
    EXPECT_EQ(what.find("s3cret"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace kenka::results
