// The results store and its spool (results/, issue #36), on real SQLite files: the schema's
// migrations run once; a match is written once, with its players' Glicko-2 ratings in the same
// transaction; a store locked by another writer fails the write, the spool keeps the result,
// and a later delivery writes it exactly once; what is not a store, or a newer one, is refused.
#include "results/result_store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include "results/glicko2.hpp"
#include "results/result_spool.hpp"

namespace kenka::results {
namespace {

namespace fs = std::filesystem;

std::string fresh(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("kenka-results-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

MatchResult match(const std::string& id, std::int64_t ended, const std::string& winner = "alice") {
  MatchResult r;
  r.match_id = id;
  r.arena = "meadow";
  r.label = "casual";
  r.started_unix_s = ended - 180;
  r.ended_unix_s = ended;
  r.seconds = 180.0;
  const std::string loser = winner == "alice" ? "bob" : "alice";
  r.players = {PlayerResult{winner, "key-" + winner, "", 1, 30.0}, PlayerResult{loser, "key-" + loser, "", 2, 10.0},
               PlayerResult{"flier 1", "", "flier", 3, 0.0}};
  r.cuts = {CutResult{0, 1, 61.5, 22.0}, CutResult{0, 2, 90.25, 18.5}};
  r.replay = "/srv/kenka/" + id + ".kenkarpl";
  r.state_hash = "9c01e4d2a1b2c3d4";
  r.host_version = "kenka-0.1.0-test";
  return r;
}

TEST(ResultStore, TheSchemaIsMadeByItsMigrationsOnce) {
  const std::string path = fresh("schema") + "/results.sqlite";
  EXPECT_EQ(open_sqlite_store(path)->schema_version(), static_cast<int>(migrations().size()));
  EXPECT_EQ(open_sqlite_store(path)->schema_version(), static_cast<int>(migrations().size())) << "opened again";
  // A store from a newer kenka is not written by an older one.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "INSERT INTO kenka_migrations VALUES (99, 'later')", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  try {
    open_sqlite_store(path);
    ADD_FAILURE() << "a store of schema 99 was opened";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("its schema is version 99, newer than this kenka's"), std::string::npos);
  }
  // A file that is not a database.
  const std::string junk = fresh("junk") + "/results.sqlite";
  std::ofstream(junk) << std::string(4096, 'x');
  EXPECT_THROW(open_sqlite_store(junk), StoreError);
}

TEST(ResultStore, AMatchIsWrittenOnceWithItsRatings) {
  auto store = open_sqlite_store(fresh("write") + "/results.sqlite");
  const MatchResult m = match("meadow-3f2a/0001", 1'767'000'000);
  EXPECT_TRUE(store->write(m));
  const auto back = store->result(m.match_id);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(to_json(*back), to_json(m)) << "every field kept";
  // The ratings are Glicko-2's from unrated players (results/glicko2.hpp), bots by their kind.
  const std::vector<Rating> want = rate_match({Rating{}, Rating{}, Rating{}}, {1, 2, 3});
  const std::vector<RatingRow> top = store->ratings(10);
  ASSERT_EQ(top.size(), 3u);
  EXPECT_EQ(top[0].player, "key:key-alice");
  EXPECT_NEAR(top[0].rating, want[0].rating, 1e-9);
  EXPECT_EQ(top[2].player, "bot:flier");
  EXPECT_NEAR(top[2].rating, want[2].rating, 1e-9);
  EXPECT_EQ(top[0].matches, 1);
  // The same match again: nothing changes.
  EXPECT_FALSE(store->write(m));
  EXPECT_NEAR(store->ratings(10)[0].rating, want[0].rating, 1e-9);
  EXPECT_EQ(store->ratings(10)[0].matches, 1);
  // A second match, bob winning: his rating rises from where it was.
  EXPECT_TRUE(store->write(match("meadow-3f2a/0002", 1'767'000'600, "bob")));
  const std::vector<RatingRow> now = store->ratings(1);
  ASSERT_EQ(now.size(), 1u);
  EXPECT_EQ(store->results("", 0, 10).size(), 2u);
  EXPECT_EQ(store->results("bob", 1'767'000'300, 10).size(), 1u);
  EXPECT_EQ(store->results("nobody", 0, 10).size(), 0u);
  EXPECT_EQ(store->results("", 0, 10)[0].match_id, "meadow-3f2a/0002") << "newest first";
}

TEST(ResultSpool, ALockedStoreLosesNothingAndWritesOnce) {
  const std::string dir = fresh("spool");
  const std::string path = dir + "/results.sqlite";
  auto store = open_sqlite_store(path);
  ResultSpool spool(dir + "/spool");
  const MatchResult m = match("meadow-3f2a/0003", 1'767'001'000);
  spool.add(m);
  EXPECT_EQ(spool.waiting(), 1u);
  // Another writer holds the store.
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK);
  const Delivery locked = spool.deliver(*store);
  EXPECT_EQ(locked.written, 0);
  EXPECT_EQ(locked.waiting, 1);
  EXPECT_NE(locked.why.find("locked"), std::string::npos) << locked.why;
  EXPECT_EQ(spool.waiting(), 1u) << "the result waits";
  sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(other);
  const Delivery later = spool.deliver(*store);
  EXPECT_EQ(later.written, 1);
  EXPECT_EQ(spool.waiting(), 0u);
  // Written, and then its file kept (a process stopped between the two): known, not twice.
  spool.add(m);
  const Delivery again = spool.deliver(*store);
  EXPECT_EQ(again.written, 0);
  EXPECT_EQ(again.known, 1);
  EXPECT_EQ(store->ratings(10)[0].matches, 1);
  // What is not a result is moved aside, said, and the rest go on.
  std::ofstream(dir + "/spool/garbage.json") << "{\"match_id\": 3";
  spool.add(match("meadow-3f2a/0004", 1'767'002'000));
  const Delivery mixed = spool.deliver(*store);
  EXPECT_EQ(mixed.written, 1);
  EXPECT_NE(mixed.why.find("is not a result"), std::string::npos) << mixed.why;
  EXPECT_TRUE(fs::exists(dir + "/spool/garbage.json.bad"));
  EXPECT_EQ(spool.waiting(), 0u);
}

TEST(MatchResult, PlacesShareTiesAndJsonComesBack) {
  EXPECT_EQ(places_of({30, 10, 10, 0}), (std::vector<int>{1, 2, 2, 4}));
  EXPECT_EQ(places_of({5, 5}), (std::vector<int>{1, 1}));
  const MatchResult m = match("x/1", 100);
  EXPECT_EQ(to_json(result_from_json(to_json(m))), to_json(m));
  nlohmann::json bad = to_json(m);
  bad.erase("players");
  EXPECT_THROW(result_from_json(bad), std::invalid_argument);
  bad = to_json(m);
  bad["seconds"] = "long";
  EXPECT_THROW(result_from_json(bad), std::invalid_argument);
  // Found by the `result` fuzz harness: a float where an integer goes was cast with undefined
  // overflow (corpus/result/regress-start-time-1.8e42.json).
  bad = to_json(m);
  bad["started_unix_s"] = 1.8e42;
  EXPECT_THROW(result_from_json(bad), std::invalid_argument);
  bad["started_unix_s"] = 18446744073709551615ull;
  EXPECT_THROW(result_from_json(bad), std::invalid_argument);
  bad = to_json(m);
  bad["players"][0]["place"] = 1e9;
  EXPECT_THROW(result_from_json(bad), std::invalid_argument);
}

}  // namespace
}  // namespace kenka::results
