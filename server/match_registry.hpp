// The matches a server runs at once (kenka serve, issue #36), as its /metrics, /healthz and
// /readyz see them: each match's thread adds its host while it runs and removes it before the
// host goes; the HTTP server's threads read them.
#pragma once

#include <cstddef>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "server/match_host.hpp"

namespace kenka::server {

class MatchRegistry {
 public:
  void add(const std::string& id, const MatchHost* host);
  void remove(const std::string& id);
  std::vector<LiveStats> live() const;

  // Ready: it takes players (not while it starts or drains). Live: its loops run.
  void set_ready(bool ready);
  bool ready() const;
  // Live while every match's thread has refreshed its figures within `stale_ms` (a tick loop
  // that hangs stops refreshing), and the server has not finished.
  bool healthy(std::int64_t now_ms, std::int64_t stale_ms = 5000) const;
  void set_finished();

  // Prometheus' text format (version 0.0.4): every metric of every match, labelled by match
  // (and label), with the server's gauges; `spool_length`: results waiting for the store.
  std::string prometheus(std::size_t spool_length) const;

 private:
  mutable std::mutex m_;
  std::map<std::string, const MatchHost*> hosts_;
  bool ready_ = false, finished_ = false;
};

// Escapes a Prometheus label value: backslash, double quote and newline.
std::string prometheus_label(const std::string& v);

}  // namespace kenka::server
