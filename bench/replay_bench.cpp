// Replays that scale with the match (issue #34): the standard match (match.hpp's
// standard_match: mixed kites on 100 m lines over the meadow's 64 x 32 x 64 wind) played by its
// bots for a given length and recorded as kenka records (version 2), then:
// - its bytes per simulated minute, against what version 1 (nothing compressed, a keyframe
//   every ten seconds, as before) would have written for the same match, measured in the same
//   run by writing that file too, a chunk at a time beside the first;
// - the writer's cost per tick, and on the ticks that write a keyframe (a host writes its
//   replay inside its tick loop);
// - `kenka replay verify` on it, as its own process: wall time and peak memory (the kernel's
//   ru_maxrss of the child).
// Usage: kenka_replay_bench [--minutes M] [--kites N] [--manja C] [--out FILE] [--kenka PATH]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "kenka/bots.hpp"
#include "kenka/match.hpp"
#include "kenka/replay.hpp"

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Version 1's bytes for the chunks version 2 wrote: the same header, hashes and end mark; the
// inputs uncompressed (52 bytes a player a tick); a keyframe, as its whole state, every ten
// seconds (version 1's writer's cadence) — the states at those ticks are the match's, so the
// bench keeps them as they pass (a keyframe's size is all that is counted).
struct Version1Size {
  std::uint64_t bytes = 8;  // the mark
  void chunk(std::uint64_t payload) { bytes += 12 + payload; }
};

struct Run {
  double record_s = 0, worst_record_ms = 0, keyframe_record_ms = 0;
  int keyframe_ticks = 0;
  std::uint64_t ticks = 0;
  std::uint64_t v1_bytes = 0, v1_keyframe_bytes = 0;
};

Run record(const kenka::MatchConfig& c, const kenka::AeroTable& aero, const std::string& path) {
  kenka::Match m = kenka::make_match(c, aero);
  m.model.wind.solver.threads = 2;  // the same states either way; the record is what is timed
  m.model.wind.run_ahead = true;
  std::vector<kenka::BotKind> kinds;
  for (const auto& p : c.players) {
    kenka::BotKind k;
    kenka::parse_bot_kind(p.bot, k);
    kinds.push_back(k);
  }
  kenka::BotSettings settings;
  settings.seed = c.seed;
  Run run;
  Version1Size v1;
  const std::uint64_t header = 4 + 8 + kenka::build_id().size() + 8 + kenka::config_to_text(c, "meadow").size();
  v1.chunk(header);
  const auto keyframe_v1 = [&](const kenka::State& s) {
    const std::uint64_t n = 16 + kenka::serialize_state(s).size();
    v1.chunk(n);
    run.v1_keyframe_bytes += 12 + n;
  };
  keyframe_v1(m.state);
  v1.chunk(16);  // the first hash
  std::uint64_t buffered = 0;
  const std::uint64_t players = c.players.size();
  const auto flush_v1 = [&] {
    if (buffered) v1.chunk(16 + 52 * players * buffered);
    buffered = 0;
  };
  kenka::ReplayWriter w(path, c, "meadow", m.state);
  const int minute = 60 * 120;
  const double t0 = now_s();
  while (!m.state.progress.over) {
    kenka::Inputs in;
    for (int i = 0; i < static_cast<int>(kinds.size()); ++i)
      in.players.push_back(kenka::bot_input(kinds[i], m.model, m.state, i, settings));
    kenka::step(m.model, m.state, in, m.workspace);
    const double r0 = now_s();
    w.record(in, m.state);
    const double ms = 1e3 * (now_s() - r0);
    run.record_s += ms / 1e3;
    run.worst_record_ms = std::max(run.worst_record_ms, ms);
    if (m.state.tick % 7200 == 0) {
      run.keyframe_record_ms += ms;
      ++run.keyframe_ticks;
    }
    // Version 1: inputs in chunks of 120, a hash every 120 ticks, a keyframe every 1200.
    if (++buffered >= 120) flush_v1();
    if (m.state.tick % 120 == 0 || m.state.tick % 1200 == 0) flush_v1();
    if (m.state.tick % 120 == 0) v1.chunk(16);
    if (m.state.tick % 1200 == 0) keyframe_v1(m.state);
    if (m.state.tick % minute == 0) {
      std::fprintf(stderr, "  %3llu min of match recorded (%.0f s)\n",
                   static_cast<unsigned long long>(m.state.tick / minute), now_s() - t0);
    }
  }
  flush_v1();
  v1.chunk(8);  // the end mark
  w.finish();
  run.ticks = m.state.tick;
  run.v1_bytes = v1.bytes;
  return run;
}

struct Child {
  double wall_s = 0;
  long max_rss_kb = 0;
  int status = -1;
};

Child run_child(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const double t0 = now_s();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execv(args[0], args.data());
    std::perror("execv");
    std::_Exit(127);
  }
  int status = 0;
  struct rusage ru {};
  ::wait4(pid, &status, 0, &ru);
  Child c;
  c.wall_s = now_s() - t0;
  c.max_rss_kb = ru.ru_maxrss;
  c.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  double minutes = 10;
  int kites = 8;
  double manja = -1;
  std::string out = (std::filesystem::temp_directory_path() / "kenka-replay-bench.kenkarpl").string();
  std::string kenka_bin = KENKA_BENCH_CLI;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--minutes")
      minutes = std::atof(v.c_str());
    else if (k == "--kites")
      kites = std::atoi(v.c_str());
    else if (k == "--manja")
      manja = std::atof(v.c_str());
    else if (k == "--out")
      out = v;
    else if (k == "--kenka")
      kenka_bin = v;
    else {
      std::fprintf(stderr,
                   "usage: kenka_replay_bench [--minutes M] [--kites N] [--manja C] [--out FILE] [--kenka PATH]\n");
      return 2;
    }
  }
  if (!std::getenv("KENKA_ASSETS")) ::setenv("KENKA_ASSETS", KENKA_BENCH_ASSET_DIR, 1);
  const kenka::AeroTable aero = kenka::AeroTable::load(kenka::asset_dir() + "/aero/flat_kite.aero");
  kenka::MatchConfig c = kenka::standard_match(kites, 1);
  c.rules.match_s = minutes * 60.0;
  if (manja >= 0)
    for (auto& p : c.players) p.line.abrasiveness = manja;
  std::fprintf(stderr, "recording the standard match, %d kites, up to %.0f min, to %s\n", kites, minutes, out.c_str());
  const Run run = record(c, aero, out);
  const kenka::Replay r = kenka::read_replay(out);
  const double played_min = run.ticks / 7200.0;
  std::size_t deltas = 0;
  for (const auto& [tick, k] : r.keyframes) deltas += k.delta ? 1 : 0;
  std::printf("match: %d kites, %.2f min played (%llu ticks)%s\n", kites, played_min,
              static_cast<unsigned long long>(run.ticks),
              run.ticks < minutes * 7200 ? " (ended before its clock)" : "");
  std::printf("version 2: %.2f MB, %.3f MB a minute: inputs %.2f MB, keyframes %.2f MB (%zu: %zu whole, %zu deltas)\n",
              r.bytes / 1e6, r.bytes / 1e6 / played_min, r.input_bytes / 1e6, r.keyframe_bytes / 1e6,
              r.keyframes.size(), r.keyframes.size() - deltas, deltas);
  std::printf("version 1 (the same match): %.2f MB, %.3f MB a minute, of which keyframes %.2f MB; v2/v1 = %.4f\n",
              run.v1_bytes / 1e6, run.v1_bytes / 1e6 / played_min, run.v1_keyframe_bytes / 1e6,
              static_cast<double>(r.bytes) / static_cast<double>(run.v1_bytes));
  std::printf("writer: %.3f ms a tick on average, worst tick %.1f ms, a keyframe's tick %.1f ms on average\n",
              1e3 * run.record_s / std::max<std::uint64_t>(run.ticks, 1), run.worst_record_ms,
              run.keyframe_ticks ? run.keyframe_record_ms / run.keyframe_ticks : 0.0);
  const Child v = run_child({kenka_bin, "replay", "verify", out});
  std::printf("kenka replay verify: exit %d, %.1f s (%.1fx real time), peak memory %.1f MB\n", v.status, v.wall_s,
              played_min * 60.0 / v.wall_s, v.max_rss_kb / 1024.0);
  return v.status == 0 ? 0 : 1;
}
