#include "client/web/frame_server.hpp"

#include <arpa/inet.h>
#include <civetweb.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <iterator>

namespace kenka::web {

namespace {

// A send that waits this long on a full socket drops the viewer (civetweb's request and
// WebSocket timeouts, which bound every write).
constexpr int kSendTimeout_ms = 5000;
constexpr int kFrameHeaderBytes = 16;  // the socket's frame message: sequence, published µs

long long steady_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void put_u64_le(unsigned char* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}

std::string escape_html(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string default_page(const std::string& title) {
  const std::string t = escape_html(title);
  return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + t +
         "</title>\n<style>body{margin:0;background:#1d2733;color:#eee;font:15px sans-serif}"
         "h1{font-size:17px;margin:10px 14px}img{display:block;max-width:100%;margin:0 auto}</style></head>\n"
         "<body><h1>" +
         t + "</h1><img id=\"stream\" src=\"/stream.mjpg\" alt=\"the match, live\"></body></html>\n";
}

FrameServer* self(const mg_connection* c) {
  return static_cast<FrameServer*>(mg_get_user_data(mg_get_context(c)));
}

// What civetweb says while it starts (why a port cannot be bound) is kept for the error; later
// lines (a viewer gone mid-send) are not worth a line on the player's terminal.
int log_message(const mg_connection* c, const char* message) {
  if (c && mg_get_context(c)) self(c)->start_log(message);
  return 1;
}

int page_handler(mg_connection* c, void*) {
  return self(c)->serve_page(c);
}
int frame_handler(mg_connection* c, void*) {
  return self(c)->serve_frame(c);
}
int stream_handler(mg_connection* c, void*) {
  return self(c)->serve_stream(c);
}
int ws_connect(const mg_connection* c, void*) {
  return self(c)->socket_connecting(c);
}
void ws_ready(mg_connection* c, void*) {
  self(c)->socket_ready(c);
}
int ws_data(mg_connection* c, int bits, char* data, std::size_t size, void*) {
  return self(c)->socket_data(c, bits, data, size);
}
void ws_close(const mg_connection* c, void*) {
  self(c)->socket_closed(c);
}

void send_text(mg_connection* c, int status, const char* type, const std::string& body) {
  mg_printf(c,
            "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\nCache-Control: no-cache\r\n"
            "Connection: close\r\n\r\n",
            status,
            status == 200   ? "OK"
            : status == 404 ? "Not Found"
                            : "Service Unavailable",
            type, body.size());
  mg_write(c, body.data(), body.size());
}

}  // namespace

struct FrameServer::Socket {
  int id = 0;
  mg_connection* conn = nullptr;
  bool closed = false;
  std::thread sender;
};

FrameServer::FrameServer(FrameServerOptions options) : opt_(std::move(options)) {
  static std::once_flag init;
  std::call_once(init, [] { mg_init_library(0); });
  if (opt_.page_html.empty()) opt_.page_html = default_page(opt_.title);
  const std::string& address = opt_.address;
  const auto colon = address.rfind(':');
  host_ = colon == std::string::npos ? "127.0.0.1" : address.substr(0, colon);
  const std::string port_text = colon == std::string::npos ? address : address.substr(colon + 1);
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (port_text.empty() || *end != '\0' || port < 0 || port > 65535)
    throw WebError(opt_.flag + " " + address + ": wants HOST:PORT, e.g. 127.0.0.1:8080");
  in_addr a{};
  if (inet_pton(AF_INET, host_.c_str(), &a) != 1)
    throw WebError(opt_.flag + " " + address + ": '" + host_ + "' is not an IPv4 address");

  mg_callbacks callbacks{};
  callbacks.log_message = log_message;
  const std::string threads = std::to_string(2 * kMaxSockets + 8);  // a worker a stream viewer or socket
  const std::string timeout = std::to_string(kSendTimeout_ms);
  std::string why;
  const int tries = port == 0 ? 1 : 1 + std::max(0, opt_.free_port_tries);
  for (int k = 0; k < tries && !ctx_; ++k) {
    if (port + k > 65535) break;
    const std::string ports = host_ + ":" + std::to_string(port + k);
    const char* config[] = {"listening_ports",
                            ports.c_str(),
                            "num_threads",
                            threads.c_str(),
                            "request_timeout_ms",
                            timeout.c_str(),
                            "websocket_timeout_ms",
                            timeout.c_str(),
                            "enable_websocket_ping_pong",
                            "yes",
                            "enable_keep_alive",
                            "no",
                            nullptr};
    char text[256] = "";
    unsigned code = 0;
    mg_error_data err{&code, text, sizeof text};
    mg_init_data init{&callbacks, this, config};
    starting_ = true;
    start_log_.clear();
    ctx_ = mg_start2(&init, &err);
    starting_ = false;
    if (!ctx_) why = start_log_.empty() ? std::string(text) : start_log_;
  }
  if (!ctx_)
    throw WebError(opt_.flag + " " + address + ": cannot listen there (" + why +
                   (tries > 1 ? ", on any of " + std::to_string(tries) + " ports from " + port_text : "") +
                   "): in use, or not an address of this machine");
  mg_server_port ports[4];
  const int n = mg_get_server_ports(ctx_, 4, ports);
  port_ = n > 0 ? ports[0].port : 0;
  // "/" matches every path that no other handler takes, so nothing else is ever served.
  mg_set_request_handler(ctx_, "/", page_handler, nullptr);
  // civetweb tries the exact paths before the prefix "/".
  mg_set_request_handler(ctx_, "/frame.jpg", frame_handler, nullptr);
  mg_set_request_handler(ctx_, "/stream.mjpg", stream_handler, nullptr);
  mg_set_websocket_handler(ctx_, "/ws", ws_connect, ws_ready, ws_data, ws_close, nullptr);
}

FrameServer::~FrameServer() {
  {
    // No handler is called once the owner is tearing down (what it refers to may be gone).
    std::lock_guard<std::mutex> lock(mutex_);
    on_message_ = nullptr;
    on_close_ = nullptr;
  }
  stop_.store(true);
  fresh_.notify_all();
  // The streams' loops and the sockets' senders see stop_ and return; mg_stop then closes the
  // sockets (their close handlers join the senders) and joins civetweb's workers.
  mg_stop(ctx_);
}

std::string FrameServer::url() const {
  return "http://" + host_ + ":" + std::to_string(port_) + "/";
}

StreamStats FrameServer::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void FrameServer::on_message(std::function<bool(const PageMessage&)> handler) {
  std::lock_guard<std::mutex> lock(mutex_);
  on_message_ = std::move(handler);
}

void FrameServer::on_close(std::function<void(int, bool)> handler) {
  std::lock_guard<std::mutex> lock(mutex_);
  on_close_ = std::move(handler);
}

void FrameServer::publish(std::vector<unsigned char> jpeg) {
  const long long us = steady_us();
  // One buffer for both: the socket's message is its 16-byte header and the JPEG, the stream
  // sends the JPEG after the header.
  auto f = std::make_shared<std::vector<unsigned char>>(kFrameHeaderBytes + jpeg.size());
  std::copy(jpeg.begin(), jpeg.end(), f->begin() + kFrameHeaderBytes);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++seq_;
    put_u64_le(f->data(), seq_);
    put_u64_le(f->data() + 8, static_cast<std::uint64_t>(us));
    frame_ = std::move(f);
    published_us_ = us;
    ++stats_.frames_published;
  }
  fresh_.notify_all();
}

void FrameServer::publish_state(std::string json) {
  auto s = std::make_shared<const std::string>(std::move(json));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = std::move(s);
    ++state_seq_;
  }
  fresh_.notify_all();
}

int FrameServer::serve_page(mg_connection* c) {
  const mg_request_info* ri = mg_get_request_info(c);
  const std::string uri = ri && ri->local_uri ? ri->local_uri : "";
  if (uri == "/" || uri == "/index.html") {
    send_text(c, 200, "text/html; charset=utf-8", opt_.page_html);
    return 200;
  }
  send_text(c, 404, "text/plain", "not here: try / or /stream.mjpg or /frame.jpg\n");
  return 404;
}

int FrameServer::serve_frame(mg_connection* c) {
  std::shared_ptr<const std::vector<unsigned char>> f;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    fresh_.wait_for(lock, std::chrono::seconds(1), [&] { return frame_ || stop_.load(); });
    f = frame_;
  }
  if (!f) {
    send_text(c, 503, "text/plain", "no frame yet\n");
    return 503;
  }
  mg_printf(c,
            "HTTP/1.1 200 OK\r\nContent-Type: image/jpeg\r\nContent-Length: %zu\r\nCache-Control: no-cache\r\n"
            "Connection: close\r\n\r\n",
            f->size() - kFrameHeaderBytes);
  mg_write(c, f->data() + kFrameHeaderBytes, f->size() - kFrameHeaderBytes);
  return 200;
}

int FrameServer::serve_stream(mg_connection* c) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.viewers_total;
    ++stats_.viewers_now;
  }
  bool dropped = false;
  mg_printf(c,
            "HTTP/1.1 200 OK\r\nContent-Type: multipart/x-mixed-replace; boundary=kenkaframe\r\n"
            "Cache-Control: no-cache\r\nConnection: close\r\n\r\n");
  std::uint64_t seen = 0;
  for (;;) {
    std::shared_ptr<const std::vector<unsigned char>> f;
    long long us = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      fresh_.wait(lock, [&] { return seq_ != seen || stop_.load(); });
      if (stop_.load()) break;
      if (seen != 0 && seq_ > seen + 1) stats_.frames_skipped += seq_ - seen - 1;
      seen = seq_;
      f = frame_;
      us = published_us_;
    }
    const std::size_t n = f->size() - kFrameHeaderBytes;
    // When it was published, by the monotonic clock, for a reader on this machine to time the
    // stream's delay.
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = mg_printf(c,
                              "--kenkaframe\r\nContent-Type: image/jpeg\r\nContent-Length: %zu\r\n"
                              "X-Kenka-Published-Us: %lld\r\n\r\n",
                              n, us) > 0 &&
                    mg_write(c, f->data() + kFrameHeaderBytes, n) > 0 && mg_write(c, "\r\n", 2) > 0;
    if (!ok) {
      // A write that gave up after the timeout is a stalled viewer, not one that left.
      dropped = std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(kSendTimeout_ms - 500);
      break;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.frames_sent;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  --stats_.viewers_now;
  if (dropped) ++stats_.viewers_dropped;
  return 200;
}

void FrameServer::start_log(const char* message) {
  if (starting_ && start_log_.empty()) start_log_ = message;
}

int FrameServer::socket_connecting(const mg_connection* c) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Sockets count from their request, not from their handshake's end: many pages asking at once
  // must not all get in before the first is ready. A request whose handshake then fails gets
  // no other handler call, so one still pending after 5 s is let go.
  const auto now = std::chrono::steady_clock::now();
  for (auto it = pending_.begin(); it != pending_.end();)
    it = now - it->second > std::chrono::seconds(5) ? pending_.erase(it) : std::next(it);
  if (stop_.load() || sockets_.size() + pending_.size() >= static_cast<std::size_t>(kMaxSockets)) {
    ++stats_.sockets_refused;
    return 1;  // civetweb closes it, and calls no other handler for it
  }
  pending_[c] = now;
  return 0;
}

void FrameServer::socket_ready(mg_connection* c) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.erase(c);
  auto s = std::make_unique<Socket>();
  s->id = next_socket_++;
  s->conn = c;
  Socket* raw = s.get();
  ++stats_.viewers_total;
  ++stats_.viewers_now;
  sockets_[c] = std::move(s);
  raw->sender = std::thread([this, raw] { send_loop(raw); });
}

void FrameServer::send_loop(Socket* s) {
  std::uint64_t seen = 0, state_seen = 0;
  for (;;) {
    std::shared_ptr<const std::vector<unsigned char>> f;
    std::shared_ptr<const std::string> state;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      fresh_.wait(lock, [&] { return seq_ != seen || state_seq_ != state_seen || s->closed || stop_.load(); });
      if (s->closed || stop_.load()) return;
      if (state_seq_ != state_seen) {
        state = state_;
        state_seen = state_seq_;
      }
      if (seq_ != seen && frame_) {
        if (seen != 0 && seq_ > seen + 1) stats_.frames_skipped += seq_ - seen - 1;
        f = frame_;
        seen = seq_;
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    bool ok = true;
    if (state) ok = mg_websocket_write(s->conn, MG_WEBSOCKET_OPCODE_TEXT, state->data(), state->size()) > 0;
    if (ok && f)
      ok = mg_websocket_write(s->conn, MG_WEBSOCKET_OPCODE_BINARY, reinterpret_cast<const char*>(f->data()),
                              f->size()) > 0;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!ok) {
      if (std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(kSendTimeout_ms - 500))
        ++stats_.viewers_dropped;
      return;  // civetweb's read loop sees the socket gone and closes it
    }
    if (f) ++stats_.frames_sent;
  }
}

int FrameServer::socket_data(mg_connection* c, int bits, const char* data, std::size_t size) {
  const int opcode = bits & 0xf;
  if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
  if (opcode == MG_WEBSOCKET_OPCODE_PING || opcode == MG_WEBSOCKET_OPCODE_PONG) return 1;
  std::function<bool(const PageMessage&)> handler;
  PageMessage m;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = sockets_.find(c);
    if (it == sockets_.end()) return 0;
    // Text messages whole (FIN set, no continuation), within the limit; nothing else.
    const bool whole_text = opcode == MG_WEBSOCKET_OPCODE_TEXT && (bits & 0x80) != 0;
    if (!whole_text || size > opt_.max_message_bytes || !on_message_) {
      ++stats_.messages_dropped;
      return 1;
    }
    m.socket = it->second->id;
    int oldest = it->second->id;
    for (const auto& [conn, s] : sockets_)
      if (!s->closed) oldest = std::min(oldest, s->id);
    m.first = oldest == m.socket;
    handler = on_message_;
  }
  m.text = std::string_view(data, size);
  const bool taken = handler(m);
  std::lock_guard<std::mutex> lock(mutex_);
  ++(taken ? stats_.messages_in : stats_.messages_dropped);
  return 1;
}

void FrameServer::socket_closed(const mg_connection* c) {
  std::unique_ptr<Socket> s;
  bool was_first = false;
  std::function<void(int, bool)> handler;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.erase(c);
    const auto it = sockets_.find(c);
    if (it == sockets_.end()) return;
    s = std::move(it->second);
    sockets_.erase(it);
    s->closed = true;
    was_first = true;
    for (const auto& [conn, other] : sockets_)
      if (other->id < s->id) was_first = false;
    --stats_.viewers_now;
    handler = on_close_;
  }
  fresh_.notify_all();
  // The sender may be in a write on this connection: it ends (the write fails or times out)
  // before civetweb frees the connection, which it does after this handler returns.
  if (s->sender.joinable()) s->sender.join();
  if (handler) handler(s->id, was_first);
}

}  // namespace kenka::web
