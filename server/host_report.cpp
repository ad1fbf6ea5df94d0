#include "server/host_report.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "kenka/percentile.hpp"
#include "server/publisher.hpp"

namespace kenka::server {

std::string result_text(const SlotTable& slots, const State& state) {
  const auto score = [&](std::size_t i) { return i < state.progress.score.size() ? state.progress.score[i] : 0.0; };
  // Who won first, so that it survives the wire's 63 characters; a shared top score (no points
  // at all included) is a draw.
  double best = -1e300;
  int leaders = 0;
  std::size_t winner = 0;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    if (score(i) > best)
      best = score(i), leaders = 1, winner = i;
    else if (score(i) == best)
      ++leaders;
  }
  std::ostringstream o;
  o.precision(3);
  o << (leaders == 1 ? slots[winner].name + " wins: " : std::string("a draw: "));
  for (std::size_t i = 0; i < slots.size(); ++i) o << (i ? ", " : "") << slots[i].name << " " << score(i);
  return o.str().substr(0, 63);
}

void HostReport::tick(Clock::time_point last_tick, Clock::time_point s0, Clock::time_point s1, bool refined) {
  stats_.refined_ticks += refined ? 1 : 0;
  steps_.push_back(std::chrono::duration<double, std::milli>(s1 - s0).count());
  periods_.push_back(std::chrono::duration<double, std::milli>(s0 - last_tick).count());
}

void HostReport::recent(std::size_t n, double& period_p50, double& period_p99, double& step_p50,
                        double& step_p99) const {
  const auto tail = [n](const std::vector<double>& v) {
    return std::vector<double>(v.end() - static_cast<std::ptrdiff_t>(std::min(n, v.size())), v.end());
  };
  // The first period is the lobby's wait, not a tick's.
  std::vector<double> periods = tail(periods_);
  if (periods.size() == periods_.size() && !periods.empty()) periods.erase(periods.begin());
  const std::vector<double> steps = tail(steps_);
  period_p50 = percentile(periods, 0.5);
  period_p99 = percentile(periods, 0.99);
  step_p50 = percentile(steps, 0.5);
  step_p99 = percentile(steps, 0.99);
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
  std::ostringstream hash;
  hash << std::hex << state_hash(match.state);
  Json j;
  j["event"] = stopped ? "closed" : "result";
  j["ticks"] = stats.ticks;
  j["seconds"] = match.state.tick * match.model.dt_s;
  j["state_hash"] = hash.str();
  j["tick_period_mean_ms"] = stats.tick_period_mean_ms;
  j["tick_period_p99_ms"] = stats.tick_period_p99_ms;
  j["late_ticks"] = stats.late_ticks;
  j["refined_ticks"] = stats.refined_ticks;
  j["step_mean_ms"] = stats.step_mean_ms;
  j["step_p99_ms"] = stats.step_p99_ms;
  j["snapshot_phase_ms"] = 1e3 * snapshot_phase_s;
  j["snapshots"] = stats.snapshots;
  j["snapshot_payload_bytes"] = stats.snapshot_payload_bytes;
  Json inputs{{"accepted", c.accepted_samples}};
  for (const auto& [reason, n] : c.by_reason()) inputs[reason] = n;
  inputs["filtered"] = slots.filtered_inputs();
  j["inputs"] = inputs;
  const JoinCounters& jc = slots.joins();
  j["joins"] = Json{{"requests", jc.requests},
                    {"accepted", jc.accepted},
                    {"refused", jc.refused},
                    {"flood", jc.flood},
                    {"bad_proof", jc.bad_proof},
                    {"challenges", jc.challenges},
                    {"rejoins", jc.rejoins},
                    {"takeovers", jc.takeovers},
                    {"spectators", jc.spectators},
                    {"spectators_refused", jc.spectators_refused},
                    {"names_sanitised", jc.names_sanitised},
                    {"replies_pruned", jc.replies_pruned},
                    {"filtered", slots.filtered_joins()}};
  j["rival_hosts"] = pub.rival_hosts();
  const OfferCounters& oc = slots.kite_offers();
  j["kite_offers"] = Json{{"offers", oc.offers}, {"claimed", oc.claimed},     {"refused", oc.refused},
                          {"forged", oc.forged}, {"malformed", oc.malformed}, {"dropped", oc.dropped}};
  j["malformed"] = stats.malformed;
  Json players = Json::array();
  for (std::size_t i = 0; i < slots.size(); ++i) {
    players.push_back(Json{{"name", slots[i].name},
                           {"bot", slots[i].bot},
                           {"joined", slots[i].joined},
                           {"connected", slots[i].connected},
                           {"score", i < match.state.progress.score.size() ? match.state.progress.score[i] : 0.0}});
  }
  j["players"] = players;
  log(buf, j);
  for (std::size_t i = 0; i < slots.size(); ++i) {
    char line[160];
    std::snprintf(line, sizeof line, "  %-16s %6.1f points%s", slots[i].name.c_str(),
                  i < match.state.progress.score.size() ? match.state.progress.score[i] : 0.0,
                  !slots[i].joined      ? "  (empty)"
                  : !slots[i].connected ? "  (disconnected)"
                                        : "");
    log(line, nullptr);
  }
}

}  // namespace kenka::server
