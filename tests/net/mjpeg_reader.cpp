// A viewer of `kenka spectate`'s stream for the tests (issue #7): reads /stream.mjpg over plain
// HTTP and decodes every JPEG with OpenCV; or holds a connection open without reading (a stalled
// viewer); or fetches the page; or looks at a browser's screenshot of the page for the stream's
// picture; or decodes the recorded video. Prints one JSON object.
//   kenka_mjpeg_reader read PORT FRAMES
//   kenka_mjpeg_reader stall PORT SECONDS
//   kenka_mjpeg_reader page PORT
//   kenka_mjpeg_reader screenshot FILE
//   kenka_mjpeg_reader video FILE
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "client/render/decoded_video.hpp"

namespace {

int connect_to(int port, int rcvbuf = 0) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (rcvbuf > 0) setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &sa.sin_addr);
  if (connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) {
    std::fprintf(stderr, "cannot connect to 127.0.0.1:%d\n", port);
    std::exit(1);
  }
  return fd;
}

void get(int fd, const std::string& path) {
  const std::string req = "GET " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
  if (send(fd, req.data(), req.size(), 0) != static_cast<ssize_t>(req.size())) std::exit(1);
}

struct Reader {
  int fd;
  std::string buf;
  bool fill() {
    char tmp[65536];
    const ssize_t n = recv(fd, tmp, sizeof tmp, 0);
    if (n <= 0) return false;
    buf.append(tmp, static_cast<std::size_t>(n));
    return true;
  }
  // Up to and including "\r\n\r\n"; false at the end of the stream.
  bool headers(std::string& out) {
    std::size_t at;
    while ((at = buf.find("\r\n\r\n")) == std::string::npos)
      if (!fill()) return false;
    out = buf.substr(0, at + 4);
    buf.erase(0, at + 4);
    return true;
  }
  bool bytes(std::size_t n, std::string& out) {
    while (buf.size() < n)
      if (!fill()) return false;
    out = buf.substr(0, n);
    buf.erase(0, n);
    return true;
  }
};

long long header_number(const std::string& h, const std::string& name) {
  const auto at = h.find(name + ": ");
  return at == std::string::npos ? -1 : std::atoll(h.c_str() + at + name.size() + 2);
}

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, p * (v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(
        stderr,
        "usage: kenka_mjpeg_reader read PORT FRAMES | stall PORT S | page PORT | screenshot FILE | video FILE\n");
    return 2;
  }
  const std::string mode = argv[1];
  if (mode == "read" && argc == 4) {
    const int want = std::atoi(argv[3]);
    Reader r{connect_to(std::atoi(argv[2])), {}};
    get(r.fd, "/stream.mjpg");
    std::string h;
    if (!r.headers(h) || h.find("multipart/x-mixed-replace") == std::string::npos) {
      std::fprintf(stderr, "not a multipart stream:\n%s\n", h.c_str());
      return 1;
    }
    int decoded = 0, w = 0, hgt = 0;
    std::set<std::size_t> distinct;
    std::vector<double> delay_ms;
    while (decoded < want) {
      std::string part, body, crlf;
      if (!r.headers(part)) break;
      const long long n = header_number(part, "Content-Length"), us = header_number(part, "X-Kenka-Published-Us");
      if (n <= 0 || !r.bytes(static_cast<std::size_t>(n), body) || !r.bytes(2, crlf)) break;
      const long long now =
          std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
              .count();
      if (us > 0) delay_ms.push_back(1e-3 * static_cast<double>(now - us));
      const cv::Mat img = cv::imdecode(std::vector<unsigned char>(body.begin(), body.end()), cv::IMREAD_COLOR);
      if (img.empty()) {
        std::fprintf(stderr, "part %d is not a JPEG\n", decoded);
        return 1;
      }
      w = img.cols;
      hgt = img.rows;
      distinct.insert(std::hash<std::string>{}(body));
      ++decoded;
    }
    std::printf(
        "{\"frames\":%d,\"width\":%d,\"height\":%d,\"distinct\":%zu,\"delay_p50_ms\":%.2f,\"delay_p99_ms\":%.2f}\n",
        decoded, w, hgt, distinct.size(), pct(delay_ms, 0.5), pct(delay_ms, 0.99));
    return decoded == want ? 0 : 1;
  }
  if (mode == "stall" && argc == 4) {
    const int fd = connect_to(std::atoi(argv[2]), 4096);
    get(fd, "/stream.mjpg");
    std::this_thread::sleep_for(std::chrono::duration<double>(std::atof(argv[3])));
    // Then what the server had sent meanwhile, without waiting for more: the stream's header
    // and the start of its frames, up to what the socket held; and whether the server had
    // hung up (it drops a viewer whose sends wait 5 s).
    std::string got;
    char tmp[65536];
    ssize_t n;
    while ((n = recv(fd, tmp, sizeof tmp, MSG_DONTWAIT)) > 0) got.append(tmp, static_cast<std::size_t>(n));
    const bool closed = n == 0;
    close(fd);
    const bool stream = got.find("200 OK") != std::string::npos &&
                        got.find("multipart/x-mixed-replace") != std::string::npos &&
                        got.find("--kenkaframe") != std::string::npos;
    std::printf("{\"stalled_s\":%s,\"bytes\":%zu,\"stream\":%s,\"closed_by_server\":%s}\n", argv[3], got.size(),
                stream ? "true" : "false", closed ? "true" : "false");
    return 0;
  }
  if (mode == "video" && argc == 3) {
    const kenka::test::DecodedVideo d = kenka::test::decode_video(argv[2]);
    std::printf("{\"frames\":%d,\"width\":%d,\"height\":%d,\"first_last_diff\":%.2f}\n", d.frames, d.size.width,
                d.size.height, d.first_last_diff);
    return d.frames > 0 ? 0 : 1;
  }
  if (mode == "page" && argc == 3) {
    Reader r{connect_to(std::atoi(argv[2])), {}};
    get(r.fd, "/");
    while (r.fill()) {
    }
    const bool ok = r.buf.find("200 OK") != std::string::npos && r.buf.find("text/html") != std::string::npos &&
                    r.buf.find("src=\"/stream.mjpg\"") != std::string::npos;
    std::printf("{\"page_ok\":%s,\"bytes\":%zu}\n", ok ? "true" : "false", r.buf.size());
    return ok ? 0 : 1;
  }
  if (mode == "screenshot") {
    const cv::Mat img = cv::imread(argv[2]);
    if (img.empty()) {
      std::fprintf(stderr, "cannot read the screenshot %s\n", argv[2]);
      return 1;
    }
    // The stream's sky (blue over red) and grass (green over both), against the page's dark
    // slate background (#1d2733).
    long sky = 0, grass = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
        if (c[0] > 150 && c[0] > c[2] + 40) ++sky;
        if (c[1] > 90 && c[1] > c[2] + 25 && c[1] > c[0] + 25) ++grass;
      }
    std::printf("{\"width\":%d,\"height\":%d,\"sky_px\":%ld,\"grass_px\":%ld}\n", img.cols, img.rows, sky, grass);
    return 0;
  }
  std::fprintf(stderr, "kenka_mjpeg_reader: bad arguments\n");
  return 2;
}
