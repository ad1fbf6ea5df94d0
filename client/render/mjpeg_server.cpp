#include "client/render/mjpeg_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

#include "client/render/egl_context.hpp"

namespace kenka::render {

namespace {

bool send_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
    if (k <= 0) {
      if (k < 0 && errno == EINTR) continue;
      return false;  // closed, or a send that waited out SO_SNDTIMEO
    }
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}
bool send_text(int fd, const std::string& s) {
  return send_all(fd, s.data(), s.size());
}

std::string page(const std::string& title) {
  return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + title +
         "</title>\n<style>body{margin:0;background:#1d2733;color:#eee;font:15px sans-serif}"
         "h1{font-size:17px;margin:10px 14px}img{display:block;max-width:100%;margin:0 auto}</style></head>\n"
         "<body><h1>" +
         title + "</h1><img id=\"stream\" src=\"/stream.mjpg\" alt=\"the match, live\"></body></html>\n";
}

}  // namespace

MjpegServer::MjpegServer(const std::string& address, const std::string& title) : title_(title) {
  const auto colon = address.rfind(':');
  host_ = colon == std::string::npos ? "127.0.0.1" : address.substr(0, colon);
  const std::string port_text = colon == std::string::npos ? address : address.substr(colon + 1);
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (port_text.empty() || *end != '\0' || port < 0 || port > 65535)
    throw RenderError("--http " + address + ": wants HOST:PORT, e.g. 127.0.0.1:8080");
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host_.c_str(), &sa.sin_addr) != 1)
    throw RenderError("--http " + address + ": '" + host_ + "' is not an IPv4 address");
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0 ||
      ::listen(listen_fd_, 16) != 0) {
    const std::string why = std::strerror(errno);
    if (listen_fd_ >= 0) ::close(listen_fd_);
    throw RenderError("--http " + address + ": cannot listen there: " + why);
  }
  socklen_t len = sizeof sa;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&sa), &len);
  port_ = ntohs(sa.sin_port);
  acceptor_ = std::thread([this] { accept_loop(); });
}

MjpegServer::~MjpegServer() {
  stop_.store(true);
  fresh_.notify_all();
  if (acceptor_.joinable()) acceptor_.join();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (int fd : viewer_fds_) ::shutdown(fd, SHUT_RDWR);
  }
  fresh_.notify_all();
  for (std::thread& t : viewers_) t.join();
  ::close(listen_fd_);
}

std::string MjpegServer::url() const {
  return "http://" + host_ + ":" + std::to_string(port_) + "/";
}

StreamStats MjpegServer::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void MjpegServer::publish(std::vector<unsigned char> jpeg) {
  auto f = std::make_shared<const std::vector<unsigned char>>(std::move(jpeg));
  const long long us =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frame_ = std::move(f);
    published_us_ = us;
    ++seq_;
    ++stats_.frames_published;
  }
  fresh_.notify_all();
}

void MjpegServer::accept_loop() {
  while (!stop_.load()) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    // A viewer whose socket will not take a frame for 5 s is dropped.
    timeval tv{5, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    timeval rv{5, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &rv, sizeof rv);
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.viewers_total;
    ++stats_.viewers_now;
    viewer_fds_.push_back(fd);
    viewers_.emplace_back([this, fd] { serve(fd); });
  }
}

void MjpegServer::serve(int fd) {
  // The request line: GET <path> HTTP/1.x (headers are read and ignored).
  std::string req;
  char buf[1024];
  while (req.find("\r\n\r\n") == std::string::npos && req.find("\n\n") == std::string::npos && req.size() < 8192) {
    const ssize_t k = ::recv(fd, buf, sizeof buf, 0);
    if (k <= 0) break;
    req.append(buf, static_cast<std::size_t>(k));
  }
  std::string path = "/";
  if (req.rfind("GET ", 0) == 0) path = req.substr(4, req.find(' ', 4) - 4);
  bool dropped = false;
  if (req.rfind("GET ", 0) != 0) {
    send_text(fd, "HTTP/1.0 405 Method Not Allowed\r\nContent-Length: 0\r\n\r\n");
  } else if (path == "/" || path == "/index.html") {
    const std::string body = page(title_);
    send_text(fd, "HTTP/1.0 200 OK\r\nContent-Type: text/html; charset=utf-8\r\nContent-Length: " +
                      std::to_string(body.size()) + "\r\nCache-Control: no-cache\r\n\r\n" + body);
  } else if (path == "/frame.jpg") {
    std::shared_ptr<const std::vector<unsigned char>> f;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      fresh_.wait_for(lock, std::chrono::seconds(5), [&] { return frame_ || stop_.load(); });
      f = frame_;
    }
    if (f) {
      send_text(fd, "HTTP/1.0 200 OK\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(f->size()) +
                        "\r\nCache-Control: no-cache\r\n\r\n");
      send_all(fd, f->data(), f->size());
    } else {
      send_text(fd, "HTTP/1.0 503 Service Unavailable\r\nContent-Length: 0\r\n\r\n");
    }
  } else if (path == "/stream.mjpg") {
    if (send_text(fd,
                  "HTTP/1.0 200 OK\r\nContent-Type: multipart/x-mixed-replace; boundary=kenkaframe\r\n"
                  "Cache-Control: no-cache\r\nConnection: close\r\n\r\n")) {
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
        // When it was published, by the monotonic clock (for a reader on this machine to time
        // the stream's delay).
        const std::string head =
            "--kenkaframe\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(f->size()) +
            "\r\nX-Kenka-Published-Us: " + std::to_string(us) + "\r\n\r\n";
        if (!send_text(fd, head) || !send_all(fd, f->data(), f->size()) || !send_text(fd, "\r\n")) {
          dropped = errno == EAGAIN || errno == EWOULDBLOCK;
          break;
        }
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.frames_sent;
      }
    }
  } else {
    const std::string body = "not here: try / or /stream.mjpg or /frame.jpg\n";
    send_text(fd, "HTTP/1.0 404 Not Found\r\nContent-Type: text/plain\r\nContent-Length: " +
                      std::to_string(body.size()) + "\r\n\r\n" + body);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  --stats_.viewers_now;
  if (dropped) ++stats_.viewers_dropped;
  viewer_fds_.erase(std::remove(viewer_fds_.begin(), viewer_fds_.end(), fd), viewer_fds_.end());
  ::close(fd);
}

}  // namespace kenka::render
