#include "server/host_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "server/publisher.hpp"

namespace kenka::server {

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(p * (v.size() - 1) + 0.5)));
  return v[k];
}

}  // namespace

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += c;
    }
  }
  return o;
}

std::string result_text(const SlotTable& slots, const State& state) {
  std::ostringstream o;
  o.precision(3);
  for (std::size_t i = 0; i < slots.size(); ++i) {
    o << (i ? ", " : "") << slots[i].name << " " << (i < state.progress.score.size() ? state.progress.score[i] : 0.0);
  }
  return o.str().substr(0, 63);
}

void HostReport::tick(Clock::time_point last_tick, Clock::time_point s0, Clock::time_point s1, bool refined) {
  stats_.refined_ticks += refined ? 1 : 0;
  steps_.push_back(std::chrono::duration<double, std::milli>(s1 - s0).count());
  periods_.push_back(std::chrono::duration<double, std::milli>(s0 - last_tick).count());
}

void HostReport::finish(bool stopped, const Match& match, const SlotTable& slots, const Publisher& pub,
                        double snapshot_phase_s, const HostLog& log) {
  HostStats& stats = stats_;
  std::vector<double>& periods = periods_;
  std::vector<double>& steps = steps_;
  periods.erase(periods.begin(), periods.begin() + std::min<std::size_t>(1, periods.size()));
  stats.ticks = match.state.tick;
  if (!periods.empty()) {
    double sum = 0;
    for (double p : periods) sum += p;
    stats.tick_period_mean_ms = sum / periods.size();
    stats.tick_period_p99_ms = percentile(periods, 0.99);
  }
  if (!steps.empty()) {
    double sum = 0;
    for (double p : steps) sum += p;
    stats.step_mean_ms = sum / steps.size();
    stats.step_p99_ms = percentile(steps, 0.99);
    stats.step_max_ms = *std::max_element(steps.begin(), steps.end());
  }
  const GateCounters& c = slots.gate().counters();
  stats.inputs_accepted = c.accepted_samples;
  stats.inputs_rejected = c.rejected();
  stats.malformed = slots.malformed();
  stats.snapshots = pub.snapshots();
  stats.snapshot_payload_bytes = pub.snapshot_payload_bytes();

  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s after %.1f s: tick period %.2f ms mean, %.2f ms p99 (%llu late); step %.2f ms mean, %.2f p99; "
                "inputs %llu accepted, %llu rejected",
                stopped ? "closed" : "ended", match.state.tick * match.model.dt_s, stats.tick_period_mean_ms,
                stats.tick_period_p99_ms, static_cast<unsigned long long>(stats.late_ticks), stats.step_mean_ms,
                stats.step_p99_ms, static_cast<unsigned long long>(stats.inputs_accepted),
                static_cast<unsigned long long>(stats.inputs_rejected));
  std::ostringstream js;
  js << "{\"event\":\"" << (stopped ? "closed" : "result") << "\",\"ticks\":" << stats.ticks
     << ",\"seconds\":" << match.state.tick * match.model.dt_s << ",\"state_hash\":\"" << std::hex
     << state_hash(match.state) << std::dec << "\",\"tick_period_mean_ms\":" << stats.tick_period_mean_ms
     << ",\"tick_period_p99_ms\":" << stats.tick_period_p99_ms << ",\"late_ticks\":" << stats.late_ticks
     << ",\"refined_ticks\":" << stats.refined_ticks << ",\"step_mean_ms\":" << stats.step_mean_ms
     << ",\"step_p99_ms\":" << stats.step_p99_ms << ",\"snapshot_phase_ms\":" << 1e3 * snapshot_phase_s
     << ",\"snapshots\":" << stats.snapshots << ",\"snapshot_payload_bytes\":" << stats.snapshot_payload_bytes
     << ",\"inputs\":{\"accepted\":" << c.accepted_samples << ",\"unknown_player\":" << c.unknown_player
     << ",\"wrong_participant\":" << c.wrong_participant << ",\"bad_token\":" << c.bad_token
     << ",\"not_finite\":" << c.not_finite << ",\"out_of_range\":" << c.out_of_range << ",\"stale\":" << c.stale
     << ",\"future\":" << c.future << ",\"flood\":" << c.flood << "},\"malformed\":" << stats.malformed
     << ",\"players\":[";
  for (std::size_t i = 0; i < slots.size(); ++i) {
    js << (i ? "," : "") << "{\"name\":\"" << json_escape(slots[i].name)
       << "\",\"bot\":" << (slots[i].bot ? "true" : "false") << ",\"joined\":" << (slots[i].joined ? "true" : "false")
       << ",\"connected\":" << (slots[i].connected ? "true" : "false")
       << ",\"score\":" << (i < match.state.progress.score.size() ? match.state.progress.score[i] : 0.0) << "}";
  }
  js << "]}";
  log(buf, js.str());
  for (std::size_t i = 0; i < slots.size(); ++i) {
    char line[160];
    std::snprintf(line, sizeof line, "  %-16s %6.1f points%s", slots[i].name.c_str(),
                  i < match.state.progress.score.size() ? match.state.progress.score[i] : 0.0,
                  !slots[i].joined      ? "  (empty)"
                  : !slots[i].connected ? "  (disconnected)"
                                        : "");
    log(line, "");
  }
}

}  // namespace kenka::server
