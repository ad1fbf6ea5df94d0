// Results writes a second (issue #36): kenka_results_bench URL N writes N finished 8-player
// matches (with 3 cuts each, and the 8 players' new ratings, in one transaction a match) into
// the store at URL, then N of the same into a spool folder (one file each, written whole:
// temp, fsync, rename), and prints both rates and their ratio. A store that many hosts share
// must take a match's result far faster than matches end; the spool is the floor every
// result pays first.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "results/result_spool.hpp"
#include "results/result_store.hpp"

using kenka::results::MatchResult;

namespace {

MatchResult match(int i) {
  MatchResult r;
  r.match_id = "bench-" + std::to_string(i / 1000) + "/" + std::to_string(i);
  r.arena = "meadow";
  r.label = "ranked";
  r.started_unix_s = 1'767'000'000 + 200 * i;
  r.ended_unix_s = r.started_unix_s + 180;
  r.seconds = 180.0;
  for (int p = 0; p < 8; ++p) {
    // Players drawn from a pool of 64, so that ratings are read back and rewritten.
    const int who = (i * 7 + p * 13) % 64;
    r.players.push_back({"player-" + std::to_string(who), "key-" + std::to_string(who), "", p + 1, 40.0 - 5 * p});
  }
  r.cuts = {{0, 5, 61.5, 22.0}, {1, 6, 90.0, 18.0}, {0, 7, 130.0, 25.0}};
  r.replay = "/var/lib/kenka/replays/" + r.match_id + ".kenkarpl";
  r.state_hash = "9c01e4d2a1b2c3d4";
  r.host_version = "bench";
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: kenka_results_bench URL N   (URL: a SQLite file or postgresql://...)\n");
    return 2;
  }
  const std::string url = argv[1];
  const int n = std::atoi(argv[2]);
  using Clock = std::chrono::steady_clock;
  try {
    auto store = kenka::results::open_store(url);
    const auto t0 = Clock::now();
    for (int i = 0; i < n; ++i) store->write(match(i));
    const double store_s = std::chrono::duration<double>(Clock::now() - t0).count();
    const std::string dir =
        std::filesystem::temp_directory_path() / ("kenka-bench-spool-" + std::to_string(::getpid()));
    kenka::results::ResultSpool spool(dir);
    const auto t1 = Clock::now();
    for (int i = 0; i < n; ++i) spool.add(match(i));
    const double spool_s = std::chrono::duration<double>(Clock::now() - t1).count();
    std::filesystem::remove_all(dir);
    std::printf(
        "%s: %d matches in %.3f s: %.1f writes/s (%.2f ms each); the spool: %.1f writes/s; store/spool time %.2f\n",
        store->describe().c_str(), n, store_s, n / store_s, 1e3 * store_s / n, n / spool_s, store_s / spool_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka_results_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
