// kenka serve --metrics HOST:PORT (issue #36): Prometheus' /metrics, /healthz and /readyz over
// civetweb, from the server's match registry.
#pragma once

#include <stdexcept>
#include <string>

#include "server/match_registry.hpp"

struct mg_context;

namespace kenka::cli {

class MetricsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ServeMetrics {
 public:
  // Listens on `address` (HOST:PORT, IPv4; port 0: any free one); throws MetricsError naming
  // the address where it cannot.
  ServeMetrics(const std::string& address, const server::MatchRegistry& registry);
  ~ServeMetrics();
  ServeMetrics(const ServeMetrics&) = delete;
  ServeMetrics& operator=(const ServeMetrics&) = delete;
  std::string address() const;  // HOST:PORT, the port as bound

  const server::MatchRegistry& registry() const { return registry_; }

 private:
  const server::MatchRegistry& registry_;
  mg_context* ctx_ = nullptr;
  std::string host_;
  int port_ = 0;
};

}  // namespace kenka::cli
