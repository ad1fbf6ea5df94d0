// The spectators' HTTP server on its own: the page, the multipart stream of the newest frames,
// a missing path, a bad address; and a viewer that never reads does not hold up publishing.
#include "client/render/mjpeg_server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "client/render/egl_context.hpp"

namespace kenka::render {
namespace {

int connect_to(int port, int receive_buffer_bytes = 0) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (receive_buffer_bytes > 0)
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &sa.sin_addr);
  EXPECT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0);
  return fd;
}

std::string fetch(int port, const std::string& path, std::size_t at_least = 0) {
  const int fd = connect_to(port);
  const std::string req = "GET " + path + " HTTP/1.0\r\n\r\n";
  send(fd, req.data(), req.size(), 0);
  std::string out;
  char buf[4096];
  timeval tv{3, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  for (;;) {
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    if (at_least && out.size() >= at_least) break;
  }
  close(fd);
  return out;
}

TEST(MjpegServer, ServesThePageTheStreamAndNothingElse) {
  MjpegServer server("127.0.0.1:0", "a test");
  ASSERT_GT(server.port(), 0);
  const std::string page = fetch(server.port(), "/");
  EXPECT_NE(page.find("200 OK"), std::string::npos);
  EXPECT_NE(page.find("src=\"/stream.mjpg\""), std::string::npos);
  EXPECT_NE(fetch(server.port(), "/nothing").find("404 Not Found"), std::string::npos);
  // The stream: frames published while the viewer reads arrive as parts.
  std::thread publisher([&] {
    for (int i = 0; i < 40; ++i) {
      server.publish(std::vector<unsigned char>(1000, static_cast<unsigned char>(i)));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  const std::string stream = fetch(server.port(), "/stream.mjpg", 5000);
  publisher.join();
  EXPECT_NE(stream.find("multipart/x-mixed-replace; boundary=kenkaframe"), std::string::npos);
  std::size_t parts = 0;
  for (std::size_t at = stream.find("--kenkaframe"); at != std::string::npos; at = stream.find("--kenkaframe", at + 1))
    ++parts;
  EXPECT_GE(parts, 3u);
  EXPECT_NE(stream.find("Content-Length: 1000"), std::string::npos);
}

TEST(MjpegServer, AViewerThatNeverReadsDoesNotHoldUpPublishing) {
  MjpegServer server("127.0.0.1:0", "a test");
  const int fd = connect_to(server.port(), 4096);  // a small window: the buffers fill at once
  const std::string req = "GET /stream.mjpg HTTP/1.0\r\n\r\n";
  send(fd, req.data(), req.size(), 0);
  // The stream's header comes before any frame: once it is here, the server is serving this
  // viewer (else the frames below could all be published before it was even accepted).
  timeval tv{5, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::string head;
  char buf[256];
  while (head.find("\r\n\r\n") == std::string::npos) {
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    ASSERT_GT(n, 0) << "no stream header";
    head.append(buf, static_cast<std::size_t>(n));
  }
  ASSERT_NE(head.find("multipart/x-mixed-replace"), std::string::npos) << head;
  // From here on the viewer never reads. 200 frames of 200 kB, far more than the socket buffers
  // hold: publish never waits for the viewer. One that did (sent the frames itself, or waited
  // for the viewer to take them) would wait on the full socket, up to the server's 5 s send
  // timeout (mjpeg_server.cpp) a send. The bound, 2.5 s over all 200 publishes (the time inside
  // publish() only, not making the frames), leaves a loaded machine room: the 200 took 0.03 to
  // 2.2 ms here on two busy cores, where a publish that sent the frames itself took 15 s for
  // the first 15.
  using Clock = std::chrono::steady_clock;
  const auto bound = std::chrono::milliseconds(2500);
  Clock::duration in_publish{};
  int published = 0;
  for (; published < 200 && in_publish < bound; ++published) {
    std::vector<unsigned char> frame(200000, 7);
    const auto t0 = Clock::now();
    server.publish(std::move(frame));
    in_publish += Clock::now() - t0;
  }
  EXPECT_LT(in_publish, bound) << "publish() waited for a viewer that never reads (" << published << " frames in "
                               << std::chrono::duration<double>(in_publish).count() << " s)";
  EXPECT_EQ(server.stats().frames_published, 200u);
  EXPECT_EQ(server.stats().viewers_now, 1u) << "the viewer was not being served";
  close(fd);
}

TEST(MjpegServer, ABadAddressIsSaidPlainly) {
  try {
    MjpegServer server("localhost:99999", "x");
    FAIL();
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("wants HOST:PORT"), std::string::npos) << e.what();
  }
  try {
    MjpegServer server("example.org:8080", "x");
    FAIL();
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("is not an IPv4 address"), std::string::npos) << e.what();
  }
  MjpegServer first("127.0.0.1:0", "x");
  try {
    MjpegServer second("127.0.0.1:" + std::to_string(first.port()), "x");
    FAIL();
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen there"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kenka::render
