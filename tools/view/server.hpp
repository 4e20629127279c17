// The view server: HTTP for the page's files (embedded in the program) and WebSocket for the live state, on
// Boost.Beast, on a thread of its own. Two kinds of WebSocket client: the page (wmaze's JSON messages) and
// Foxglove (subprotocol foxglove.websocket.v1). A client that cannot keep up loses frames, never the run; one that
// sends garbage or a frame over the size limit, or stops answering, is dropped; connections are bounded.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "store.hpp"

namespace wmaze::view {

struct Endpoint {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;  // 0: any free port (the URL printed says which)
};
// "PORT" or "HOST:PORT" ("[::1]:PORT" for an IPv6 address); throws std::invalid_argument naming `option`.
[[nodiscard]] Endpoint parse_endpoint(const std::string& option, const std::string& text);
// Whether the address stays on this machine (127.x, ::1, localhost).
[[nodiscard]] bool is_loopback(const std::string& host);

struct Limits {
  int max_connections = 16;          // HTTP and WebSocket together; more are closed at once
  std::size_t max_message = 65536;   // bytes of one client message; a larger frame drops the client
  std::chrono::milliseconds http_timeout{5000};  // for a whole request
  std::chrono::milliseconds ws_idle{6000};       // no data (nor an answer to a ping) for this long: dropped
  std::size_t max_queued = 8;        // messages waiting to be written to one client
  std::chrono::milliseconds tick{33};  // ~30 updates a second
};

struct ServerStats {
  std::int64_t connections = 0;  // accepted
  std::int64_t refused = 0;      // over the connection bound
  std::int64_t pages = 0;        // page WebSockets opened
  std::int64_t foxglove = 0;     // Foxglove WebSockets opened
  std::int64_t ready_pages = 0;  // pages that said they had drawn the first state
  std::int64_t dropped = 0;      // clients closed for garbage, a huge frame, a timeout or a broken connection
  std::int64_t frames_sent = 0;
  std::int64_t frames_skipped = 0;  // not sent because the client had not taken the previous ones yet
};

class Server {
 public:
  // hello: the part every page gets first (scene, SOM map, mode; a replay's episodes and paths). feed: the store
  // the run publishes into (host/view's LiveFeed, wmaze-sim's), or nullptr for a replay. Throws std::runtime_error
  // when the address cannot be used.
  Server(const Endpoint& endpoint, nlohmann::json hello, Store* feed, const Limits& limits = {});
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  [[nodiscard]] std::uint16_t port() const;
  [[nodiscard]] std::string url() const;
  // Waits until a page has drawn its first state or a Foxglove client has connected (or the time is up); true if
  // one has.
  bool wait_for_client(std::chrono::milliseconds timeout);
  [[nodiscard]] ServerStats stats() const;
  // A new stage of a many-stage run (reproduce), its feed restarted: every page gets `hello` and the new stage's
  // state from the start. Returns once the server has taken it.
  void restart(nlohmann::json hello);
  // Sends the last state to every client (at the end of a run, so the pages show the finished run).
  void flush(std::chrono::milliseconds timeout);

  struct Impl;  // Beast and Asio stay in server.cpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace wmaze::view
