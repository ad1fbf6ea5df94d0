// kenka ratings and kenka results (issue #36): the leaderboard and the past matches, from the
// results store; and what a host does with its finished match (keep_result).
#include "cli/results_command.hpp"

#include <cinttypes>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/json_out.hpp"
#include "results/result_spool.hpp"

namespace kenka::cli {

namespace {

const char* kRatingsHelp =
    "usage: kenka ratings [--top N] [--results STORE] [--json]\n"
    "\n"
    "The leaderboard: every player rated by the matches the store holds, best first, with the\n"
    "rating's deviation (how sure it is: 350 for a newcomer, narrowing as they play) and their\n"
    "matches. Ratings are Glicko-2's (Glickman), from each match's places: every pair of its\n"
    "players a game the better place won. A person is rated by their identity key, a bot by its\n"
    "kind, so a bot's strength is known.\n"
    "\n"
    "options:\n"
    "  --top N          how many (default 20)\n"
    "  --results STORE  the store: a SQLite file (default $XDG_DATA_HOME/kenka/results.sqlite)\n"
    "  --json           one JSON array\n";

const char* kResultsHelp =
    "usage: kenka results [--player NAME] [--since DATE] [--limit N] [--results STORE] [--json]\n"
    "\n"
    "The matches the store holds, newest first: each one's id (which `kenka replay` finds its\n"
    "replay by), when it ended, its arena, who came where with how many points, and its cuts.\n"
    "\n"
    "options:\n"
    "  --player NAME    only matches this name played in\n"
    "  --since DATE     only matches ended on or after it (YYYY-MM-DD, UTC)\n"
    "  --limit N        at most N (default 20)\n"
    "  --results STORE  the store (default $XDG_DATA_HOME/kenka/results.sqlite)\n"
    "  --json           one JSON array\n";

std::string when(std::int64_t unix_s) {
  const std::time_t t = static_cast<std::time_t>(unix_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M", &tm);
  return b;
}

// "2026-12-25" as the Unix time of its midnight, UTC; UsageError otherwise.
std::int64_t day_of(const std::string& text) {
  std::tm tm{};
  const char* end = strptime(text.c_str(), "%Y-%m-%d", &tm);
  if (!end || *end != '\0') throw UsageError("--since wants a date, YYYY-MM-DD, not '" + text + "'");
  return static_cast<std::int64_t>(timegm(&tm));
}

std::string store_url(const Args& a) {
  const std::string s = a.str("results", "");
  return s == "default" ? std::string() : s;
}

}  // namespace

void keep_result(const std::string& url, const std::string& spool_dir, const results::MatchResult& r,
                 const std::function<void(const std::string&, const Json&)>& log) {
  try {
    results::ResultSpool spool(spool_dir.empty() ? results::ResultSpool::default_dir() : spool_dir);
    spool.add(r);  // first: a store that fails, or a process stopped now, loses nothing
    std::unique_ptr<results::ResultStore> store;
    results::Delivery d;
    try {
      store = results::open_store(url);
      d = spool.deliver(*store);
    } catch (const results::StoreError& e) {
      d.waiting = static_cast<int>(spool.waiting());
      d.why = e.what();
    }
    if (d.waiting > 0) {
      log("results: " + d.why + "; " + std::to_string(d.waiting) + " result" + (d.waiting == 1 ? "" : "s") +
              " waiting in " + spool.dir() + " (written when a host next reaches the store)",
          Json{{"event", "results"}, {"written", d.written}, {"waiting", d.waiting}, {"why", d.why}});
      return;
    }
    std::string text = "results: match " + r.match_id + " written to " + store->describe();
    if (d.written + d.known > 1) text += " with " + std::to_string(d.written + d.known - 1) + " that had waited";
    Json ratings = Json::array();
    for (const results::RatingRow& row : store->ratings(1000)) {
      for (const results::PlayerResult& p : r.players) {
        if (p.identity() != row.player) continue;
        char b[96];
        std::snprintf(b, sizeof b, "%s %.0f (+-%.0f)", p.name.c_str(), row.rating, 2 * row.deviation);
        text += std::string(ratings.empty() ? "; ratings: " : ", ") + b;
        ratings.push_back(
            Json{{"player", row.player}, {"name", p.name}, {"rating", row.rating}, {"deviation", row.deviation}});
      }
    }
    if (!d.why.empty()) text += " (" + d.why + ")";
    log(text, Json{{"event", "results"},
                   {"store", store->describe()},
                   {"match", r.match_id},
                   {"written", d.written},
                   {"known", d.known},
                   {"ratings", ratings}});
  } catch (const results::StoreError& e) {
    log(std::string("results: ") + e.what() + "; this match's result is not kept",
        Json{{"event", "results"}, {"written", 0}, {"why", e.what()}});
  }
}

void check_store(const std::string& url, const std::function<void(const std::string&, const Json&)>& log) {
  try {
    auto store = results::open_store(url);
    results::ResultSpool spool(results::ResultSpool::default_dir());
    const results::Delivery d = spool.deliver(*store);
    std::string text =
        "results: into " + store->describe() + " (schema " + std::to_string(store->schema_version()) + ")";
    if (d.written + d.known > 0) text += "; " + std::to_string(d.written + d.known) + " that had waited written now";
    if (d.waiting > 0 || !d.why.empty()) text += "; " + d.why;
    log(text, Json{{"event", "results_store"},
                   {"store", store->describe()},
                   {"delivered", d.written + d.known},
                   {"waiting", d.waiting}});
  } catch (const results::StoreError& e) {
    log(std::string("results: ") + e.what() + " (the match is played; its result will wait in the spool)",
        Json{{"event", "results_store"}, {"why", e.what()}});
  }
}

std::string replay_path_of(const std::string& file_or_match, const std::string& url) {
  std::error_code ec;
  if (std::filesystem::exists(file_or_match, ec)) return file_or_match;
  // Only a name of a result's shape (ID/16 hex digits) is looked up, and only in a store that
  // is there: a mistyped file name must not make an empty store in the user's data folder.
  const std::size_t slash = file_or_match.rfind('/');
  if (slash == std::string::npos || file_or_match.size() - slash - 1 != 16 ||
      file_or_match.find_first_not_of("0123456789abcdef", slash + 1) != std::string::npos)
    return file_or_match;
  const std::string store_url = url == "default" ? std::string() : url;
  if (store_url.empty() && !std::filesystem::exists(results::default_store_path(), ec)) return file_or_match;
  try {
    auto store = results::open_store(store_url);
    if (const auto r = store->result(file_or_match); r && !r->replay.empty()) return r->replay;
  } catch (const results::StoreError&) {
    // No store: the name is a file that is not there, and the reader says so.
  }
  return file_or_match;
}

int ratings_command(const std::vector<std::string>& argv) {
  try {
    Args a(argv, {"top", "results"}, {"json", "help"});
    if (a.has("help")) {
      std::fputs(kRatingsHelp, stdout);
      return 0;
    }
    const int top = static_cast<int>(a.integer_in("top", 20, 1, 100000));
    auto store = results::open_store(store_url(a));
    const std::vector<results::RatingRow> rows = store->ratings(top);
    if (a.has("json")) {
      Json j = Json::array();
      for (const auto& r : rows)
        j.push_back(Json{{"player", r.player},
                         {"name", r.name},
                         {"rating", r.rating},
                         {"deviation", r.deviation},
                         {"volatility", r.volatility},
                         {"matches", r.matches}});
      print_json(j);
      return 0;
    }
    if (rows.empty()) {
      std::printf("no one is rated yet in %s\n", store->describe().c_str());
      return 0;
    }
    std::printf("%4s  %-24s %8s %8s %8s  %s\n", "", "player", "rating", "+-(95%)", "matches", "rated as");
    for (std::size_t i = 0; i < rows.size(); ++i)
      std::printf("%4zu  %-24s %8.0f %8.0f %8d  %s\n", i + 1, rows[i].name.c_str(), rows[i].rating,
                  2 * rows[i].deviation, rows[i].matches, rows[i].player.c_str());
    return 0;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka ratings: %s\n", e.what());
    return 2;
  } catch (const results::StoreError& e) {
    std::fprintf(stderr, "kenka ratings: %s\n", e.what());
    return 1;
  }
}

int results_command(const std::vector<std::string>& argv) {
  try {
    Args a(argv, {"player", "since", "limit", "results"}, {"json", "help"});
    if (a.has("help")) {
      std::fputs(kResultsHelp, stdout);
      return 0;
    }
    const std::int64_t since = a.has("since") ? day_of(a.str("since", "")) : 0;
    const int limit = static_cast<int>(a.integer_in("limit", 20, 1, 100000));
    auto store = results::open_store(store_url(a));
    const std::vector<results::MatchResult> rows = store->results(a.str("player", ""), since, limit);
    if (a.has("json")) {
      Json j = Json::array();
      for (const auto& r : rows) j.push_back(Json::parse(results::to_json(r).dump()));
      print_json(j);
      return 0;
    }
    if (rows.empty()) std::printf("no matches in %s\n", store->describe().c_str());
    for (const results::MatchResult& r : rows) {
      std::printf("%s  %s  %s, %.0f s%s%s\n", when(r.ended_unix_s).c_str(), r.match_id.c_str(), r.arena.c_str(),
                  r.seconds, r.replay.empty() ? "" : "; replay ", r.replay.c_str());
      for (int place = 1; place <= static_cast<int>(r.players.size()); ++place)
        for (const results::PlayerResult& p : r.players)
          if (p.place == place)
            std::printf("    %d. %-24s %6.1f points%s\n", p.place, p.name.c_str(), p.points,
                        p.bot.empty() ? "" : " (bot)");
      for (const results::CutResult& c : r.cuts) {
        const auto name = [&](int seat) {
          return seat >= 0 && seat < static_cast<int>(r.players.size()) ? r.players[seat].name : std::string("?");
        };
        std::printf("    cut at %.1f s: %s cut %s's line, %.1f m up\n", c.at_s, name(c.cutter).c_str(),
                    name(c.cut).c_str(), c.height_m);
      }
    }
    return 0;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka results: %s\n", e.what());
    return 2;
  } catch (const results::StoreError& e) {
    std::fprintf(stderr, "kenka results: %s\n", e.what());
    return 1;
  }
}

}  // namespace kenka::cli
