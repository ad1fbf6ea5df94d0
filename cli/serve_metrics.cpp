#include "cli/serve_metrics.hpp"

#include <arpa/inet.h>
#include <civetweb.h>

#include <chrono>
#include <cstdlib>
#include <mutex>

#include "results/result_spool.hpp"

namespace kenka::cli {

namespace {

const ServeMetrics& self(const mg_connection* c) {
  return *static_cast<const ServeMetrics*>(mg_get_user_data(mg_get_context(c)));
}

void reply(mg_connection* c, int status, const char* type, const std::string& body) {
  mg_printf(c,
            "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\nCache-Control: no-store\r\n"
            "Connection: close\r\n\r\n",
            status,
            status == 200   ? "OK"
            : status == 404 ? "Not Found"
            : status == 405 ? "Method Not Allowed"
                            : "Service Unavailable",
            type, body.size());
  mg_write(c, body.data(), body.size());
}

bool is_get(mg_connection* c) {
  const mg_request_info* ri = mg_get_request_info(c);
  const std::string m = ri && ri->request_method ? ri->request_method : "";
  if (m == "GET" || m == "HEAD") return true;
  reply(c, 405, "text/plain", "GET only\n");
  return false;
}

std::size_t spool_length() {
  try {
    return results::ResultSpool(results::ResultSpool::default_dir()).waiting();
  } catch (const std::exception&) {
    return 0;
  }
}

int metrics_handler(mg_connection* c, void*) {
  if (is_get(c)) reply(c, 200, "text/plain; version=0.0.4", self(c).registry().prometheus(spool_length()));
  return 1;
}

int healthz_handler(mg_connection* c, void*) {
  if (!is_get(c)) return 1;
  const auto now =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
  const bool ok = self(c).registry().healthy(now);
  reply(c, ok ? 200 : 503, "text/plain", ok ? "live\n" : "a tick loop has stopped\n");
  return 1;
}

int readyz_handler(mg_connection* c, void*) {
  if (!is_get(c)) return 1;
  const bool ok = self(c).registry().ready();
  reply(c, ok ? 200 : 503, "text/plain", ok ? "ready\n" : "not taking players (starting or draining)\n");
  return 1;
}

int other_handler(mg_connection* c, void*) {
  reply(c, 404, "text/plain", "kenka serve answers /metrics, /healthz and /readyz\n");
  return 1;
}

}  // namespace

ServeMetrics::ServeMetrics(const std::string& address, const server::MatchRegistry& registry) : registry_(registry) {
  static std::once_flag library;
  std::call_once(library, [] { mg_init_library(0); });
  const auto colon = address.rfind(':');
  if (colon == std::string::npos) throw MetricsError("--metrics " + address + ": wants HOST:PORT, e.g. 127.0.0.1:9464");
  host_ = address.substr(0, colon);
  const std::string port_text = address.substr(colon + 1);
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (port_text.empty() || *end != '\0' || port < 0 || port > 65535)
    throw MetricsError("--metrics " + address + ": the port must be 0 to 65535");
  in_addr a{};
  if (inet_pton(AF_INET, host_.c_str(), &a) != 1)
    throw MetricsError("--metrics " + address + ": '" + host_ + "' is not an IPv4 address");
  const std::string ports = host_ + ":" + std::to_string(port);
  const char* config[] = {"listening_ports",   ports.c_str(), "num_threads", "4", "request_timeout_ms", "5000",
                          "enable_keep_alive", "no",          nullptr};
  char text[256] = "";
  unsigned code = 0;
  mg_error_data err{&code, text, sizeof text};
  mg_callbacks callbacks{};
  mg_init_data init{&callbacks, this, config};
  ctx_ = mg_start2(&init, &err);
  if (!ctx_)
    throw MetricsError("--metrics " + address + ": cannot listen there (" + std::string(text) +
                       "): in use, or not an address of this machine");
  mg_server_port bound[2];
  port_ = mg_get_server_ports(ctx_, 2, bound) > 0 ? bound[0].port : static_cast<int>(port);
  mg_set_request_handler(ctx_, "/", other_handler, nullptr);
  mg_set_request_handler(ctx_, "/metrics", metrics_handler, nullptr);
  mg_set_request_handler(ctx_, "/healthz", healthz_handler, nullptr);
  mg_set_request_handler(ctx_, "/readyz", readyz_handler, nullptr);
}

ServeMetrics::~ServeMetrics() {
  mg_stop(ctx_);
}

std::string ServeMetrics::address() const {
  return host_ + ":" + std::to_string(port_);
}

}  // namespace kenka::cli
