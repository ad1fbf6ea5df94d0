// The spectators' stream over HTTP: `/` is a page that shows the live picture, `/stream.mjpg`
// the frames as multipart/x-mixed-replace JPEGs (Motion JPEG, what browsers show in an <img>),
// `/frame.jpg` the newest frame alone. POSIX sockets and a thread a viewer: each viewer gets the
// newest frame when it is ready for one, so a slow or stalled reader only misses frames (and is
// dropped after a send has waited 5 s); the renderer never waits for anyone.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace kenka::render {

struct StreamStats {
  std::uint64_t frames_published = 0;
  std::uint64_t frames_sent = 0;     // over all viewers
  std::uint64_t frames_skipped = 0;  // frames a viewer was too slow for
  std::uint64_t viewers_total = 0, viewers_now = 0, viewers_dropped = 0;
};

class MjpegServer {
 public:
  // Listens on "host:port" (port 0: any free one). Throws RenderError naming the address and why
  // (in use, not an address).
  MjpegServer(const std::string& address, const std::string& title);
  ~MjpegServer();
  MjpegServer(const MjpegServer&) = delete;
  MjpegServer& operator=(const MjpegServer&) = delete;

  // The newest frame (a JPEG); returns at once.
  void publish(std::vector<unsigned char> jpeg);
  int port() const { return port_; }
  std::string url() const;
  StreamStats stats() const;

 private:
  void accept_loop();
  void serve(int fd);
  int listen_fd_ = -1, port_ = 0;
  std::string host_, title_;
  std::atomic<bool> stop_{false};
  std::thread acceptor_;
  mutable std::mutex mutex_;
  std::condition_variable fresh_;
  std::shared_ptr<const std::vector<unsigned char>> frame_;
  std::uint64_t seq_ = 0;
  long long published_us_ = 0;  // steady clock
  StreamStats stats_;
  std::vector<std::thread> viewers_;
  std::vector<int> viewer_fds_;
};

}  // namespace kenka::render
