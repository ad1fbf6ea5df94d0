// kenka serve (issue #36): a server that stays up. It runs N matches at once, each on its own
// thread with its own world, all on one DDS participant; each match that ends makes room for
// the rotation's next. SIGTERM or SIGINT drains it; a second signal stops it at once.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <thread>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/json_out.hpp"
#include "cli/results_command.hpp"
#include "cli/serve_metrics.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/replay.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/secure_mode.hpp"
#include "results/result_spool.hpp"
#include "server/match_host.hpp"
#include "server/rotation.hpp"

namespace kenka::cli {

namespace {

const char* kHelp =
    "usage: kenka serve [options]\n"
    "\n"
    "A server that stays up: it runs N matches at once, each on its own thread, all on one DDS\n"
    "participant, and when one ends the rotation's next takes its place. Players find them with\n"
    "`kenka list` and join with `kenka join --match ID` (or `--any`). Each match's log lines\n"
    "begin with its id; with --json, one JSON object a line, each with its \"match\".\n"
    "\n"
    "options:\n"
    "  --matches N         matches at once, 1 to 64 (default 2)\n"
    "  --rotation FILE     the matches to offer, round and round (docs/operations.md, \"The\n"
    "                      rotation file\"); default: one casual 4-slot meadow match whose free\n"
    "                      slots a fighter and a flier take after 60 s\n"
    "  --replays DIR       write each match's replay into DIR (ID-YYYYmmdd-HHMMSS.kenkarpl)\n"
    "  --keep-replays K    keep the newest K replays in DIR (default 200; 0: all)\n"
    "  --keep-days D       and none older than D days (default: no limit)\n"
    "  --results STORE     keep every finished match and the players' ratings: `default` for\n"
    "                      $XDG_DATA_HOME/kenka/results.sqlite, or a SQLite file; a store that\n"
    "                      is down or locked loses nothing (the spool, as for kenka host)\n"
    "  --metrics HOST:PORT serve Prometheus' /metrics, /healthz and /readyz (docs/operations.md)\n"
    "  --drain-timeout S   on SIGTERM or SIGINT, how long running matches may play on before\n"
    "                      they are stopped (default 300); a second signal stops them at once\n"
    "  --domain ID         DDS domain, 0..230 (default 0)\n"
    "  --secure FOLDER     secure mode: the server's identity (kenka certs issue ... --role host)\n"
    "  --budget KBIT/S     each client's snapshots and haptic feed (default 256; kenka host)\n"
    "  --json              the log as JSON lines\n"
    "  --assets DIR        asset folder (default $KENKA_ASSETS or the installed assets)\n"
    "\n"
    "Draining: the server takes no new players, closes the lobbies, lets running matches finish\n"
    "(up to --drain-timeout), writes every replay and result, and exits 0. /readyz answers 503\n"
    "from the first signal, so that an orchestrator sends no one new.\n"
    "Exit status: 0 drained or stopped, 1 it failed, 2 bad arguments or rotation.\n";

std::atomic<int> g_signals{0};
extern "C" void on_serve_signal(int) {
  g_signals.fetch_add(1);
}

struct ServeOptions {
  int matches = 2;
  std::vector<server::RotationEntry> rotation;
  std::string replays_dir;
  int keep_replays = 200;
  double keep_days = 0.0;  // 0: no limit
  bool keep = false;
  std::string results_url;
  std::string metrics;
  double drain_timeout_s = 300.0;
  int domain = 0;
  std::string secure_dir;
  double budget_kbit_s = 256.0;
  bool json = false;
};

std::string utc_stamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y%m%d-%H%M%S", &tm);
  return b;
}

// The replays in `dir` beyond the newest `keep`, or older than `days`, are deleted; only
// finished ones (a match's own .kenkarpl: one being written has another name until it ends,
// .kenkarpl.part). A .part untouched for two hours is a crashed server's (a match is at most an
// hour, and its writer writes every few seconds): deleted too.
int prune_replays(const std::string& dir, int keep, double days) {
  namespace fs = std::filesystem;
  std::vector<std::pair<fs::file_time_type, fs::path>> files;
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  int removed = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file(ec) || e.is_symlink(ec)) continue;
    const std::string name = e.path().filename().string();
    const auto written = e.last_write_time(ec);
    if (name.size() > 14 && name.compare(name.size() - 14, 14, ".kenkarpl.part") == 0) {
      if (now - written > std::chrono::hours(2) && fs::remove(e.path(), ec)) ++removed;
      continue;
    }
    if (e.path().extension() != ".kenkarpl") continue;
    files.emplace_back(written, e.path());
  }
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; i < files.size(); ++i) {
    const double age_days = std::chrono::duration<double>(now - files[i].first).count() / 86400.0;
    if ((keep > 0 && static_cast<int>(i) >= keep) || (days > 0.0 && age_days > days)) {
      if (fs::remove(files[i].second, ec)) ++removed;
    }
  }
  return removed;
}

class Server {
 public:
  explicit Server(ServeOptions o) : o_(std::move(o)), aero_(AeroTable::load(asset_dir() + "/aero/flat_kite.aero")) {}

  int run() {
    const std::string dds = net::use_loopback_config_unless_set();
    say("serve: DDS " + dds, Json{{"event", "dds"}, {"config", dds}});
    participant_ = net::Owned(net::make_participant(o_.domain, o_.secure_dir));
    if (o_.keep) {
      std::lock_guard<std::mutex> g(results_mutex_);
      check_store(o_.results_url, [this](const std::string& t, const Json& j) { say("serve: " + t, j); });
    }
    if (!o_.metrics.empty()) {
      metrics_ = std::make_unique<ServeMetrics>(o_.metrics, registry_);
      say("serve: metrics on http://" + metrics_->address() + "/metrics (and /healthz, /readyz)",
          Json{{"event", "metrics"}, {"address", metrics_->address()}});
    }
    say("serve: " + std::to_string(o_.matches) + (o_.matches == 1 ? " match" : " matches") +
            " at once from a rotation of " + std::to_string(o_.rotation.size()) + " entr" +
            (o_.rotation.size() == 1 ? "y" : "ies") + " on domain " + std::to_string(o_.domain) +
            (o_.replays_dir.empty() ? "" : ", replays in " + o_.replays_dir),
        Json{{"event", "serving"},
             {"matches", o_.matches},
             {"rotation", o_.rotation.size()},
             {"domain", o_.domain},
             {"replays", o_.replays_dir}});
    std::vector<std::thread> workers;
    running_.store(o_.matches);
    for (int i = 0; i < o_.matches; ++i) workers.emplace_back([this, i] { worker(i); });
    registry_.set_ready(true);
    // The signals: the first drains, the second stops; and the spool retried now and then.
    double drain_started = -1.0;
    const auto t0 = std::chrono::steady_clock::now();
    double last_retry = 0.0;
    while (running_.load() > 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const int sig = g_signals.load();
      if (sig >= 1 && !drain_.load()) {
        drain_.store(true);
        registry_.set_ready(false);
        drain_started = t;
        say("serve: draining: no new players; running matches finish within " +
                std::to_string(static_cast<int>(o_.drain_timeout_s)) + " s (a second signal stops them now)",
            Json{{"event", "draining"}, {"timeout_s", o_.drain_timeout_s}});
      }
      if (!stop_.load() && (sig >= 2 || (drain_started >= 0.0 && t - drain_started > o_.drain_timeout_s))) {
        stop_.store(true);
        say(sig >= 2 ? "serve: stopping now (a second signal): every replay is closed as it stands"
                     : "serve: the drain's time is up: stopping the matches still running",
            Json{{"event", "stopping"}, {"why", sig >= 2 ? "second signal" : "drain timeout"}});
      }
      if (o_.keep && t - last_retry > 60.0) {
        last_retry = t;
        retry_spool();
      }
    }
    for (std::thread& w : workers) w.join();
    registry_.set_finished();
    say("serve: done: " + std::to_string(played_.load()) + (played_.load() == 1 ? " match" : " matches") +
            " played to the end, " + std::to_string(stopped_.load()) + " stopped or closed",
        Json{{"event", "done"}, {"finished", played_.load()}, {"stopped", stopped_.load()}});
    metrics_.reset();
    scope_down();
    return 0;
  }

 private:
  void say(const std::string& text, const Json& js) {
    std::lock_guard<std::mutex> g(log_mutex_);
    if (o_.json) {
      if (!js.is_null()) print_json(js);
    } else {
      std::printf("%s\n", text.c_str());
    }
    std::fflush(stdout);
  }

  void retry_spool() {
    try {
      if (results::ResultSpool(results::ResultSpool::default_dir()).waiting() == 0) return;
    } catch (const std::exception&) {
      return;
    }
    std::lock_guard<std::mutex> g(results_mutex_);
    check_store(o_.results_url, [this](const std::string& t, const Json& j) { say("serve: " + t, j); });
  }

  // `phase`: the worker's place in the tick period (its matches' ticks fall there).
  server::HostSettings settings_of(const server::RotationEntry& e, double phase) const {
    server::HostSettings hs;
    hs.match_id = server::fresh_match_id(e.name);
    hs.arena_ref = e.offer.arena;
    hs.config = server::offer_config(e.offer);
    hs.config.wind_hz = std::max(1, std::min(hs.config.wind_hz, hs.tick_hz));
    hs.start_when_full = e.offer.start_after_s < 0.0;
    hs.start_after_s = std::max(0.0, e.offer.start_after_s);
    hs.label = e.offer.label;
    hs.own_kites = e.offer.own_kites;
    hs.fill_bots = e.offer.fill_bots;
    hs.fill_after_s = e.offer.fill_after_s;
    hs.domain = o_.domain;
    hs.secure_dir = o_.secure_dir;
    hs.budget_kbit_s = o_.budget_kbit_s;
    // Each match's tick on its thread, its wind step ahead on another that runs in the cores'
    // idle time: a tick's own work stays short and even (bench/RESULTS.md, "kenka serve").
    hs.threads = 2;
    hs.wind_in_idle_time = true;
    hs.participant = participant_.get();
    hs.tick_phase = phase;
    if (!o_.replays_dir.empty()) hs.record = o_.replays_dir + "/" + hs.match_id + "-" + utc_stamp() + ".kenkarpl";
    return hs;
  }

  // One of the N: match after match until the drain.
  void worker(int index) {
    while (!drain_.load() && !stop_.load()) {
      const std::size_t k = next_entry_.fetch_add(1) % o_.rotation.size();
      const server::RotationEntry& e = o_.rotation[k];
      std::string id = "?";
      try {
        server::HostSettings hs = settings_of(e, static_cast<double>(index) / o_.matches);
        id = hs.match_id;
        const std::string prefix = "[" + id + "] ";
        server::HostLog log = [this, prefix, id](const std::string& text, const Json& js) {
          Json j = js;
          if (j.is_object() && !j.contains("match")) j["match"] = id;  // a result names its run: id/incarnation
          say(prefix + text, j);
        };
        server::MatchHost host(hs, aero_, log);
        // In the registry while it runs, out before it goes (whatever it throws).
        struct Listed {
          server::MatchRegistry& r;
          const std::string& id;
          ~Listed() { r.remove(id); }
        } listed{registry_, id};
        registry_.add(id, &host);
        host.run(stop_, &drain_);
        if (host.finished()) {
          ++played_;
        } else {
          ++stopped_;
        }
        if (o_.keep && host.result()) {
          std::lock_guard<std::mutex> g(results_mutex_);
          keep_result(o_.results_url, "", *host.result(), log);
        }
        if (!o_.replays_dir.empty()) {
          const int removed = prune_replays(o_.replays_dir, o_.keep_replays, o_.keep_days);
          if (removed > 0)
            say("serve: replays: " + std::to_string(removed) + " old one" + (removed == 1 ? "" : "s") +
                    " removed from " + o_.replays_dir,
                Json{{"event", "replays_pruned"}, {"removed", removed}});
        }
      } catch (const std::exception& ex) {
        ++failed_;
        say("serve: match " + id + " (worker " + std::to_string(index) + ", entry [" + e.name +
                "]) failed: " + ex.what() + "; the next takes its place in 5 s",
            Json{{"event", "match_failed"}, {"match", id}, {"entry", e.name}, {"what", ex.what()}});
        for (int i = 0; i < 100 && !drain_.load() && !stop_.load(); ++i)
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }
    --running_;
  }

  void scope_down() { participant_.reset(); }

  ServeOptions o_;
  AeroTable aero_;
  net::Owned participant_;
  std::atomic<bool> drain_{false}, stop_{false};
  std::atomic<int> running_{0}, played_{0}, stopped_{0}, failed_{0};
  std::atomic<std::size_t> next_entry_{0};
  std::mutex log_mutex_, results_mutex_;
  server::MatchRegistry registry_;
  std::unique_ptr<ServeMetrics> metrics_;
};

}  // namespace

int serve_command(const std::vector<std::string>& argv) {
  ServeOptions o;
  try {
    Args a(argv,
           {"matches", "rotation", "replays", "keep-replays", "keep-days", "results", "metrics", "drain-timeout",
            "domain", "secure", "budget", "assets"},
           {"json", "help"});
    if (a.has("help")) {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (a.has("assets")) ::setenv("KENKA_ASSETS", a.str("assets", "").c_str(), 1);
    o.matches = static_cast<int>(a.integer_in("matches", 2, 1, 64));
    o.rotation = a.has("rotation") ? server::load_rotation(a.str("rotation", "")) : server::default_rotation();
    o.replays_dir = a.str("replays", "");
    if (!o.replays_dir.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(o.replays_dir, ec);
      if (!std::filesystem::is_directory(o.replays_dir) || ::access(o.replays_dir.c_str(), W_OK) != 0)
        throw UsageError("--replays " + o.replays_dir + ": not a folder this user can write in");
    }
    o.keep_replays = static_cast<int>(a.integer_in("keep-replays", 200, 0, 1000000));
    o.keep_days = a.num("keep-days", 0.0);
    if (!(o.keep_days >= 0.0 && o.keep_days <= 36500.0)) throw UsageError("--keep-days must be 0 to 36500");
    o.keep = a.has("results");
    o.results_url = a.str("results", "");
    if (o.results_url == "default") o.results_url.clear();
    o.metrics = a.str("metrics", "");
    o.drain_timeout_s = a.num("drain-timeout", 300.0);
    if (!(o.drain_timeout_s >= 0.0 && o.drain_timeout_s <= 86400.0))
      throw UsageError("--drain-timeout must be 0 to 86400 s");
    o.domain = static_cast<int>(a.integer_in("domain", 0, 0, 230));
    o.secure_dir = a.str("secure", "");
    if (!o.secure_dir.empty()) {
      const net::SecureIdentity id = net::load_secure_identity(o.secure_dir);
      if (id.role != "host")
        throw UsageError("--secure " + o.secure_dir + " is a " + id.role +
                         "'s identity; the server needs one issued --role host");
    }
    o.budget_kbit_s = static_cast<double>(a.integer_in("budget", 256, 32, 100000));
    o.json = a.has("json");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka serve: %s\n", e.what());
    return 2;
  } catch (const server::RotationError& e) {
    std::fprintf(stderr, "kenka serve: %s\n", e.what());
    return 2;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka serve: %s\n", e.what());
    return 2;
  } catch (const net::NetError& e) {
    std::fprintf(stderr, "kenka serve: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, on_serve_signal);
  std::signal(SIGTERM, on_serve_signal);
  try {
    Server s(std::move(o));
    return s.run();
  } catch (const MetricsError& e) {
    std::fprintf(stderr, "kenka serve: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka serve: %s\n", e.what());
    return 1;
  }
}

}  // namespace kenka::cli
