#include "server/match_registry.hpp"

#include <cstdio>
#include <sstream>

namespace kenka::server {

void MatchRegistry::add(const std::string& id, const MatchHost* host) {
  std::lock_guard<std::mutex> g(m_);
  hosts_[id] = host;
}

void MatchRegistry::remove(const std::string& id) {
  std::lock_guard<std::mutex> g(m_);
  hosts_.erase(id);
}

std::vector<LiveStats> MatchRegistry::live() const {
  std::lock_guard<std::mutex> g(m_);
  std::vector<LiveStats> out;
  for (const auto& [id, h] : hosts_) {
    out.push_back(h->live());
    if (out.back().match_id.empty()) out.back().match_id = id;  // not refreshed yet
  }
  return out;
}

void MatchRegistry::set_ready(bool ready) {
  std::lock_guard<std::mutex> g(m_);
  ready_ = ready;
}

bool MatchRegistry::ready() const {
  std::lock_guard<std::mutex> g(m_);
  return ready_ && !finished_;
}

void MatchRegistry::set_finished() {
  std::lock_guard<std::mutex> g(m_);
  finished_ = true;
}

bool MatchRegistry::healthy(std::int64_t now_ms, std::int64_t stale_ms) const {
  if ([this] {
        std::lock_guard<std::mutex> g(m_);
        return finished_;
      }())
    return false;
  for (const LiveStats& l : live())
    if (l.refreshed_ms != 0 && now_ms - l.refreshed_ms > stale_ms) return false;
  return true;
}

std::string prometheus_label(const std::string& v) {
  std::string out;
  for (char c : v) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '"')
      out += "\\\"";
    else if (c == '\n')
      out += "\\n";
    else
      out += c;
  }
  return out;
}

namespace {

struct Writer {
  std::ostringstream o;
  Writer() { o.precision(9); }
  void head(const char* name, const char* type, const char* help) {
    o << "# HELP " << name << " " << help << "\n# TYPE " << name << " " << type << "\n";
  }
  void line(const char* name, const std::string& labels, double v) {
    o << name;
    if (!labels.empty()) o << "{" << labels << "}";
    o << " " << v << "\n";
  }
  void line(const char* name, const std::string& labels, std::uint64_t v) {
    o << name;
    if (!labels.empty()) o << "{" << labels << "}";
    o << " " << v << "\n";
  }
};

std::string match_labels(const LiveStats& l) {
  return "match=\"" + prometheus_label(l.match_id) + "\",label=\"" + prometheus_label(l.label) + "\"";
}

}  // namespace

std::string MatchRegistry::prometheus(std::size_t spool_length) const {
  const std::vector<LiveStats> all = live();
  Writer w;
  w.head("kenka_up", "gauge", "1 while the server runs its tick loops.");
  w.line("kenka_up", "", std::uint64_t{1});
  w.head("kenka_ready", "gauge", "1 while the server takes new players (0 while it starts or drains).");
  w.line("kenka_ready", "", std::uint64_t{ready() ? 1u : 0u});
  w.head("kenka_matches", "gauge", "Matches by phase.");
  for (const char* phase : {"lobby", "running", "over", "closing"}) {
    std::uint64_t n = 0;
    for (const LiveStats& l : all) n += l.phase == phase ? 1 : 0;
    w.line("kenka_matches", std::string("phase=\"") + phase + "\"", n);
  }
  w.head("kenka_matches_running", "gauge", "Matches whose world is ticking.");
  std::uint64_t running = 0;
  for (const LiveStats& l : all) running += l.phase == "running" ? 1 : 0;
  w.line("kenka_matches_running", "", running);
  w.head("kenka_result_spool_length", "gauge", "Finished matches' results waiting for the results store.");
  w.line("kenka_result_spool_length", "", static_cast<std::uint64_t>(spool_length));

  w.head("kenka_slots", "gauge", "A match's slots.");
  for (const LiveStats& l : all) w.line("kenka_slots", match_labels(l), static_cast<std::uint64_t>(l.slots));
  w.head("kenka_players", "gauge", "A match's slots taken, by people and bots.");
  for (const LiveStats& l : all) w.line("kenka_players", match_labels(l), static_cast<std::uint64_t>(l.players));
  w.head("kenka_players_connected", "gauge", "A match's people whose clients are connected.");
  for (const LiveStats& l : all)
    w.line("kenka_players_connected", match_labels(l), static_cast<std::uint64_t>(l.connected));
  w.head("kenka_ticks_total", "counter", "World ticks stepped.");
  for (const LiveStats& l : all) w.line("kenka_ticks_total", match_labels(l), l.ticks);
  w.head("kenka_late_ticks_total", "counter", "Ticks that ended more than a tick late.");
  for (const LiveStats& l : all) w.line("kenka_late_ticks_total", match_labels(l), l.late_ticks);
  w.head("kenka_tick_period_seconds", "gauge", "The tick period's quantiles over the last 10 s of ticks.");
  for (const LiveStats& l : all) {
    w.line("kenka_tick_period_seconds", match_labels(l) + ",quantile=\"0.5\"", l.tick_period_p50_ms / 1e3);
    w.line("kenka_tick_period_seconds", match_labels(l) + ",quantile=\"0.99\"", l.tick_period_p99_ms / 1e3);
  }
  w.head("kenka_step_seconds", "gauge", "The world step's time, quantiles over the last 10 s of ticks.");
  for (const LiveStats& l : all) {
    w.line("kenka_step_seconds", match_labels(l) + ",quantile=\"0.5\"", l.step_p50_ms / 1e3);
    w.line("kenka_step_seconds", match_labels(l) + ",quantile=\"0.99\"", l.step_p99_ms / 1e3);
  }
  w.head("kenka_inputs_accepted_total", "counter", "Input samples the gate took.");
  for (const LiveStats& l : all) w.line("kenka_inputs_accepted_total", match_labels(l), l.inputs_accepted);
  w.head("kenka_inputs_refused_total", "counter", "Input samples the gate refused, by reason.");
  for (const LiveStats& l : all)
    for (const auto& [reason, n] : l.inputs_refused)
      w.line("kenka_inputs_refused_total", match_labels(l) + ",reason=\"" + prometheus_label(reason) + "\"", n);
  w.head("kenka_sent_bytes_total", "counter",
         "Snapshot payloads and haptic feeds sent, by player slot (\"public\": the spectators' stream).");
  for (const LiveStats& l : all) {
    for (std::size_t i = 0; i < l.bytes_to_player.size(); ++i)
      w.line("kenka_sent_bytes_total", match_labels(l) + ",player=\"" + std::to_string(i) + "\"", l.bytes_to_player[i]);
    w.line("kenka_sent_bytes_total", match_labels(l) + ",player=\"public\"", l.public_bytes);
  }
  return w.o.str();
}

}  // namespace kenka::server
