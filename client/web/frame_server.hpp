// The pictures served to a browser, on civetweb: a page at `/`, the newest frames as Motion JPEG
// at `/stream.mjpg` (what an <img> shows, and what tools want: a plain URL), the newest frame
// alone at `/frame.jpg`, and a WebSocket at `/ws` that carries each frame as a binary message
// (so that a page can time it) and the view's state as text, and brings the page's messages back.
//
// What holds, whoever is on the other end:
// - publish() and publish_state() return at once: each viewer gets the newest frame when it is
//   ready for one, so a slow viewer only misses frames and the renderer never waits for anyone;
// - a viewer whose socket takes nothing is dropped: civetweb gives up on a write after 5 s
//   without progress (a stalled viewer goes within about 15 s);
// - no file of this machine is served: every path but the four above is a 404;
// - a page's message over `max_message_bytes`, or a binary one, is dropped and counted, never
//   handed on; the handler sees only text, and must treat it as untrusted.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

struct mg_context;
struct mg_connection;

namespace kenka::web {

// The address cannot be listened on, or is not an address: the message names it and why.
struct WebError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct StreamStats {
  std::uint64_t frames_published = 0;
  std::uint64_t frames_sent = 0;     // over all viewers, the stream's and the sockets'
  std::uint64_t frames_skipped = 0;  // frames a viewer was too slow for
  std::uint64_t viewers_total = 0, viewers_now = 0, viewers_dropped = 0;  // the stream's and the sockets'
  std::uint64_t messages_in = 0;                                          // handed to the handler
  std::uint64_t messages_dropped = 0;                                     // too long, binary, or refused by the handler
  std::uint64_t sockets_refused = 0;                                      // over kMaxSockets at once
};

struct FrameServerOptions {
  std::string address = "127.0.0.1:0";  // HOST:PORT, an IPv4 address; port 0: any free one
  std::string flag = "--http";          // how the user named the address, for errors
  std::string title = "kenka";
  std::string page_html;  // `/`; empty: a page with the title and the stream
  // Where the port is taken, try the next ones up to this many (the player's view, whose
  // default port may be in use by another player on the same machine).
  int free_port_tries = 0;
  std::size_t max_message_bytes = 1024;
};

// A page's message: which socket (numbered from 1 in the order they connected), whether it is
// the oldest one still open (the one that may control), and its text.
struct PageMessage {
  int socket = 0;
  bool first = false;
  std::string_view text;
};

class FrameServer {
 public:
  static constexpr int kMaxSockets = 8;

  // Throws WebError naming the address and why (in use, not an address of this machine).
  explicit FrameServer(FrameServerOptions options);
  ~FrameServer();
  FrameServer(const FrameServer&) = delete;
  FrameServer& operator=(const FrameServer&) = delete;

  // The newest frame, a JPEG.
  void publish(std::vector<unsigned char> jpeg);
  // The newest state, a JSON text every socket gets once after it changes (and on connecting).
  void publish_state(std::string json);

  // Called on civetweb's threads, one message at a time per socket; return false to count the
  // message as dropped (malformed). Set before the first page connects. The handlers may be
  // called until the destructor begins: what they refer to must outlive the server.
  void on_message(std::function<bool(const PageMessage&)> handler);
  // Called when a socket closes, with whether it was the first one.
  void on_close(std::function<void(int socket, bool was_first)> handler);

  int port() const { return port_; }
  std::string url() const;
  StreamStats stats() const;

  // civetweb's callbacks (C functions) come here; not for other callers.
  int serve_page(mg_connection* c);
  int serve_frame(mg_connection* c);
  int serve_stream(mg_connection* c);
  int socket_connecting(const mg_connection* c);
  void socket_ready(mg_connection* c);
  int socket_data(mg_connection* c, int bits, const char* data, std::size_t size);
  void socket_closed(const mg_connection* c);
  void start_log(const char* message);

 private:
  struct Socket;
  void send_loop(Socket* s);
  FrameServerOptions opt_;
  std::string host_;
  int port_ = 0;
  mg_context* ctx_ = nullptr;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::condition_variable fresh_;
  std::shared_ptr<const std::vector<unsigned char>> frame_;
  std::uint64_t seq_ = 0;
  long long published_us_ = 0;  // steady clock
  std::shared_ptr<const std::string> state_;
  std::uint64_t state_seq_ = 0;
  StreamStats stats_;
  int next_socket_ = 1;
  std::atomic<bool> starting_{false};
  std::string start_log_;  // civetweb's first complaint while starting
  std::map<const mg_connection*, std::chrono::steady_clock::time_point> pending_;  // asked, not yet ready
  std::map<const mg_connection*, std::unique_ptr<Socket>> sockets_;                // keyed by address only to find one
  std::function<bool(const PageMessage&)> on_message_;
  std::function<void(int, bool)> on_close_;
};

}  // namespace kenka::web
