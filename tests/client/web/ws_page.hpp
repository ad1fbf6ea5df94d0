// A page as the tests see one: civetweb's own WebSocket client (a second implementation of RFC
// 6455 beside the server's side), keeping what it received, in order.
#pragma once

#include <civetweb.h>
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

namespace kenka::test {

struct Page {
  std::mutex mutex;
  std::condition_variable got;
  std::vector<std::string> texts;
  std::vector<std::vector<unsigned char>> frames;
  bool closed = false;
  mg_connection* conn = nullptr;

  static int on_data(mg_connection*, int bits, char* data, std::size_t n, void* user) {
    auto* p = static_cast<Page*>(user);
    std::lock_guard<std::mutex> lock(p->mutex);
    if ((bits & 0xf) == MG_WEBSOCKET_OPCODE_TEXT) p->texts.emplace_back(data, n);
    if ((bits & 0xf) == MG_WEBSOCKET_OPCODE_BINARY) p->frames.emplace_back(data, data + n);
    p->got.notify_all();
    return 1;
  }
  static void on_close(const mg_connection*, void* user) {
    auto* p = static_cast<Page*>(user);
    std::lock_guard<std::mutex> lock(p->mutex);
    p->closed = true;
    p->got.notify_all();
  }
  bool open(int port) {
    char err[256] = "";
    conn = mg_connect_websocket_client("127.0.0.1", port, 0, err, sizeof err, "/ws", nullptr, on_data, on_close, this);
    EXPECT_NE(conn, nullptr) << err;
    return conn != nullptr;
  }
  void send_text(const std::string& s) {
    mg_websocket_client_write(conn, MG_WEBSOCKET_OPCODE_TEXT, s.data(), s.size());
  }
  void send_binary(const std::string& s) {
    mg_websocket_client_write(conn, MG_WEBSOCKET_OPCODE_BINARY, s.data(), s.size());
  }
  template <class Pred>
  bool wait(Pred pred) {
    std::unique_lock<std::mutex> lock(mutex);
    return got.wait_for(lock, std::chrono::seconds(20), [&] { return pred(*this); });
  }
  ~Page() {
    if (conn) mg_close_connection(conn);
  }
};

}  // namespace kenka::test
