// The browser's server on its own: the page, the multipart stream of the newest frames, nothing
// else of this machine served, a bad or taken address; a viewer that never reads does not hold up
// publishing; and the WebSocket: the state and the frames out, the page's messages in, with
// hostile pages (too long, binary, not WebSocket at all, too many) dropped and counted while the
// server goes on. The WebSocket peer is civetweb's own client, a second implementation of the
// protocol (RFC 6455) beside the server's side; the hostile one writes raw bytes.
#include "client/web/frame_server.hpp"

#include <arpa/inet.h>
#include <civetweb.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "tests/client/web/ws_page.hpp"

namespace kenka::web {
namespace {

using test::Page;

using namespace std::chrono_literals;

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

FrameServerOptions local(std::string page = {}) {
  FrameServerOptions o;
  o.title = "a test";
  o.page_html = std::move(page);
  return o;
}

template <class Pred>
bool eventually(Pred pred, int seconds = 5) {
  for (int i = 0; i < 100 * seconds; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return pred();
}

TEST(FrameServer, ServesThePageTheStreamAndNothingElse) {
  FrameServer server(local());
  ASSERT_GT(server.port(), 0);
  const std::string page = fetch(server.port(), "/");
  EXPECT_NE(page.find("200 OK"), std::string::npos);
  EXPECT_NE(page.find("src=\"/stream.mjpg\""), std::string::npos);
  EXPECT_NE(page.find("<title>a test</title>"), std::string::npos);
  // Nothing of the machine is served: no document root, no listing, no way up.
  for (const char* path : {"/nothing", "/etc/passwd", "/../../../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd",
                           "/index.html/../../etc/passwd", "/CMakeLists.txt"}) {
    const std::string got = fetch(server.port(), path);
    EXPECT_NE(got.find("404 Not Found"), std::string::npos) << path << ": " << got.substr(0, 200);
    EXPECT_EQ(got.find("root:"), std::string::npos) << path;
  }
  EXPECT_NE(fetch(server.port(), "/frame.jpg").find("503 Service Unavailable"), std::string::npos) << "no frame yet";
  // The stream: frames published while the viewer reads arrive as parts.
  std::thread publisher([&] {
    for (int i = 0; i < 40; ++i) {
      server.publish(std::vector<unsigned char>(1000, static_cast<unsigned char>(i)));
      std::this_thread::sleep_for(10ms);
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
  EXPECT_NE(stream.find("X-Kenka-Published-Us: "), std::string::npos);
  // The newest frame alone: the last one published, its bytes whole.
  const std::string frame = fetch(server.port(), "/frame.jpg");
  ASSERT_NE(frame.find("Content-Type: image/jpeg"), std::string::npos);
  EXPECT_EQ(frame.substr(frame.size() - 1000), std::string(1000, static_cast<char>(39)));
}

TEST(FrameServer, ThePageGivenIsThePageServed) {
  FrameServer server(local("<!DOCTYPE html><p>the player's view</p>"));
  EXPECT_NE(fetch(server.port(), "/").find("<p>the player's view</p>"), std::string::npos);
  EXPECT_NE(fetch(server.port(), "/index.html").find("<p>the player's view</p>"), std::string::npos);
}

TEST(FrameServer, AViewerThatNeverReadsDoesNotHoldUpPublishing) {
  FrameServer server(local());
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
  // timeout a send. The bound, 2.5 s over all 200 publishes (the time inside publish() only,
  // not making the frames), leaves a loaded machine room: publishing copies the frame once.
  using Clock = std::chrono::steady_clock;
  const auto bound = 2500ms;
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
  // And the stalled viewer is dropped, so it holds no worker for long: civetweb gives up on a
  // write after 5 s without progress, a frame's parts in turn (14 s here, on 2 busy cores). A
  // viewer is found stalled by a write that times out, so the stream goes on as a live one does,
  // a frame every 100 ms: without, a viewer whose thread was descheduled while all 200 frames
  // were published wrote only the last, into an empty socket buffer, and then waited for a next
  // frame that never came (on a loaded machine, twice in a full `ctest -j2`).
  int polls = 0;
  EXPECT_TRUE(eventually(
      [&] {
        if (++polls % 10 == 0) server.publish(std::vector<unsigned char>(200000, 7));
        return server.stats().viewers_now == 0;
      },
      60))
      << "the stalled viewer was never dropped";
  EXPECT_EQ(server.stats().viewers_dropped, 1u);
  close(fd);
}

TEST(FrameServer, ABadOrTakenAddressIsSaidPlainly) {
  auto error_of = [](const std::string& address, int tries = 0) {
    FrameServerOptions o;
    o.address = address;
    o.flag = "--view";
    o.free_port_tries = tries;
    try {
      FrameServer server(o);
    } catch (const WebError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("localhost:99999").find("--view localhost:99999: wants HOST:PORT"), std::string::npos);
  EXPECT_NE(error_of("example.org:8080").find("is not an IPv4 address"), std::string::npos);
  EXPECT_NE(error_of("10.255.255.1:8080").find("cannot listen there"), std::string::npos);
  FrameServer first(local());
  const std::string taken = error_of("127.0.0.1:" + std::to_string(first.port()));
  EXPECT_NE(taken.find("cannot listen there"), std::string::npos) << taken;
  EXPECT_NE(taken.find("in use"), std::string::npos) << taken;
}

TEST(FrameServer, FindsTheNextFreePortWhereAskedTo) {
  FrameServer first(local());
  FrameServerOptions o = local();
  o.address = "127.0.0.1:" + std::to_string(first.port());
  o.free_port_tries = 20;
  FrameServer second(o);
  EXPECT_GT(second.port(), first.port());
  EXPECT_LE(second.port(), first.port() + 20);
  EXPECT_NE(fetch(second.port(), "/").find("200 OK"), std::string::npos);
}

TEST(FrameServer, ASocketGetsTheStateThenEachNewFrameWithItsNumberAndTime) {
  FrameServer server(local());
  server.publish_state(R"({"phase":"waiting"})");
  Page page;
  ASSERT_TRUE(page.open(server.port()));
  ASSERT_TRUE(page.wait([](Page& p) { return !p.texts.empty(); })) << "no state on connecting";
  EXPECT_EQ(page.texts.front(), R"({"phase":"waiting"})");
  const auto before_us =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
  server.publish(std::vector<unsigned char>{0xff, 0xd8, 1, 2, 3});
  ASSERT_TRUE(page.wait([](Page& p) { return !p.frames.empty(); })) << "no frame";
  const std::vector<unsigned char> f = page.frames.front();
  ASSERT_EQ(f.size(), 16u + 5u);
  std::uint64_t seq = 0, us = 0;
  for (int i = 7; i >= 0; --i) seq = seq << 8 | f[i];
  for (int i = 15; i >= 8; --i) us = us << 8 | f[i];
  EXPECT_EQ(seq, 1u);
  EXPECT_GE(static_cast<long long>(us), before_us);
  EXPECT_EQ(std::vector<unsigned char>(f.begin() + 16, f.end()), (std::vector<unsigned char>{0xff, 0xd8, 1, 2, 3}));
  server.publish_state(R"({"phase":"flying"})");
  ASSERT_TRUE(page.wait([](Page& p) { return p.texts.size() >= 2; }));
  EXPECT_EQ(page.texts.back(), R"({"phase":"flying"})");
  EXPECT_EQ(server.stats().viewers_now, 1u);
}

TEST(FrameServer, ThePagesMessagesComeInAndTheOldestPageIsFirst) {
  // What the handlers write to outlives the server: they may be called until it is gone (a
  // page closed at the end of the test is handled on civetweb's thread).
  std::mutex m;
  std::vector<std::pair<int, bool>> got;  // socket, first
  std::vector<std::string> texts;
  std::vector<std::pair<int, bool>> closed;
  FrameServer server(local());
  server.on_message([&](const PageMessage& pm) {
    std::lock_guard<std::mutex> lock(m);
    got.emplace_back(pm.socket, pm.first);
    texts.emplace_back(pm.text);
    return pm.text != "refuse me";
  });
  server.on_close([&](int socket, bool was_first) {
    std::lock_guard<std::mutex> lock(m);
    closed.emplace_back(socket, was_first);
  });
  auto a = std::make_unique<Page>();
  ASSERT_TRUE(a->open(server.port()));
  ASSERT_TRUE(eventually([&] { return server.stats().viewers_now == 1; }));
  Page b;
  ASSERT_TRUE(b.open(server.port()));
  ASSERT_TRUE(eventually([&] { return server.stats().viewers_now == 2; }));
  a->send_text(R"({"hand":[0.1,0.2]})");
  ASSERT_TRUE(eventually([&] { return server.stats().messages_in == 1; }));
  b.send_text("from b");
  ASSERT_TRUE(eventually([&] { return server.stats().messages_in == 2; }));
  b.send_text("refuse me");
  ASSERT_TRUE(eventually([&] { return server.stats().messages_dropped == 1; }));
  a.reset();  // the first page goes: the second becomes first
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return closed.size() == 1;
  }));
  b.send_text("b again");
  ASSERT_TRUE(eventually([&] { return server.stats().messages_in == 3; }));
  std::lock_guard<std::mutex> lock(m);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0], std::make_pair(1, true));
  EXPECT_EQ(texts[0], R"({"hand":[0.1,0.2]})");
  EXPECT_EQ(got[1], std::make_pair(2, false));
  EXPECT_EQ(got[3], std::make_pair(2, true));
  EXPECT_EQ(closed[0], std::make_pair(1, true));
}

TEST(FrameServer, HostilePagesAreDroppedAndCountedAndTheServerGoesOn) {
  std::atomic<int> handled{0};  // outlives the server (its handler may run until the server goes)
  FrameServerOptions o = local();
  o.max_message_bytes = 64;
  FrameServer server(o);
  server.on_message([&](const PageMessage&) {
    ++handled;
    return true;
  });
  {
    Page p;
    ASSERT_TRUE(p.open(server.port()));
    p.send_text(std::string(65, 'x'));  // one over the limit
    p.send_binary("binary is not a message here");
    p.send_text(std::string(64, 'y'));  // at the limit: taken
    ASSERT_TRUE(eventually([&] { return server.stats().messages_in == 1; }));
    EXPECT_EQ(server.stats().messages_dropped, 2u);
    EXPECT_EQ(handled, 1);
  }
  // Not WebSocket at all after the upgrade: a frame header that claims 2^63 bytes, and garbage.
  {
    const int fd = connect_to(server.port());
    const std::string upgrade =
        "GET /ws HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";
    send(fd, upgrade.data(), upgrade.size(), MSG_NOSIGNAL);
    const unsigned char huge[] = {0x81, 0xff, 0x7f, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 1, 2, 3, 4};
    send(fd, huge, sizeof huge, MSG_NOSIGNAL);
    std::vector<unsigned char> junk(4096);
    for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<unsigned char>(i * 37 + 11);
    send(fd, junk.data(), junk.size(), MSG_NOSIGNAL);
    close(fd);
  }
  // More pages than it serves at once: the rest are refused, those served go on.
  std::vector<std::unique_ptr<Page>> pages;
  for (int i = 0; i < FrameServer::kMaxSockets + 3; ++i) {
    auto p = std::make_unique<Page>();
    char err[256] = "";
    p->conn = mg_connect_websocket_client("127.0.0.1", server.port(), 0, err, sizeof err, "/ws", nullptr, Page::on_data,
                                          Page::on_close, p.get());
    pages.push_back(std::move(p));
  }
  EXPECT_TRUE(eventually([&] { return server.stats().sockets_refused >= 3; }));
  EXPECT_LE(server.stats().viewers_now, static_cast<std::uint64_t>(FrameServer::kMaxSockets));
  pages.clear();
  EXPECT_TRUE(eventually([&] { return server.stats().viewers_now == 0; }));
  // And it still serves a page and a new socket.
  EXPECT_NE(fetch(server.port(), "/").find("200 OK"), std::string::npos);
  Page last;
  ASSERT_TRUE(last.open(server.port()));
  last.send_text("still here");
  EXPECT_TRUE(eventually([&] { return server.stats().messages_in == 2; }));
}

}  // namespace
}  // namespace kenka::web
