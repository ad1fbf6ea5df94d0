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

int connect_to(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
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
  const int fd = connect_to(server.port());
  const std::string req = "GET /stream.mjpg HTTP/1.0\r\n\r\n";
  send(fd, req.data(), req.size(), 0);
  // 200 frames of 200 kB, far more than the socket buffers hold: publish never waits for the
  // viewer (were it to, each frame would wait out the 5 s send timeout, past the test's limit).
  for (int i = 0; i < 200; ++i) server.publish(std::vector<unsigned char>(200000, 7));
  EXPECT_EQ(server.stats().frames_published, 200u);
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
