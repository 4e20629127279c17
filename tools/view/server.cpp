// The view server on Boost.Beast: one io_context on one thread, so the sessions need no locks between them; the
// run's state comes in through the store's short copies (store.hpp).
#include "server.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <future>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include <opencv2/imgcodecs.hpp>  // the flags; the codecs come from the plugin

#include "assets.hpp"
#include "codecs/codecs.hpp"
#include "cli/numbers.hpp"
#include "foxglove.hpp"

namespace wmaze::view {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

Endpoint parse_endpoint(const std::string& option, const std::string& text) {
  Endpoint e;
  std::string port = text;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find("]:");
    if (close == std::string::npos) throw std::invalid_argument(text + ": expected [ADDRESS]:PORT");
    e.host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else if (const auto colon = text.rfind(':'); colon != std::string::npos) {
    e.host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  if (e.host.empty()) throw std::invalid_argument(text + ": the host before ':' is empty");
  e.port = static_cast<std::uint16_t>(cli::whole_in(option == "port" ? "port" : option + " port", port, {0, 65535}));
  return e;
}

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.starts_with("127.");
}

namespace {

std::uint64_t unix_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

json trail_json(const std::vector<TrailPoint>& t) {
  json a = json::array();
  for (const TrailPoint& p : t) a.push_back({p.x_m, p.y_m});
  return a;
}

json episode_json(const EpisodeRow& r) {
  return {r.trial, r.phase, r.episode, r.start_index, r.moves, r.found ? 1 : 0, r.goal_segment, r.cell};
}

}  // namespace

struct Session;

struct Server::Impl {
  Limits limits;
  json hello;
  std::string hello_text;
  Store* feed;
  // Optional so that ~Impl destroys them first: the handlers still queued hold sessions, whose slots count here.
  std::optional<net::io_context> io{std::in_place, 1};
  std::optional<tcp::acceptor> acceptor{std::in_place, *io};
  std::optional<net::steady_timer> timer{std::in_place, *io};
  std::thread thread;
  ~Impl() {
    acceptor.reset();
    timer.reset();
    io.reset();
  }
  std::uint16_t port = 0;
  std::string host;

  // Touched only on the io thread.
  int active = 0;
  std::vector<std::weak_ptr<Session>> sessions;
  LiveSample latest;
  bool have_sample = false;
  std::vector<EpisodeRow> episodes;
  std::vector<double> running_mean;  // per episode of `episodes`, over the last 10 of its trial and phase
  std::vector<std::vector<TrailPoint>> trails;
  std::uint64_t trails_version = 0;
  json state;  // the part of the page message every page shares, rebuilt when the sample changes
  std::uint64_t state_version = 0;  // counts the rebuilds of `state`
  std::uint64_t built_from = ~std::uint64_t{0};  // the sample version and flags `state` was built from
  int bins_per_camera = 18;
  bool with_links = false;  // a run over serial links: the page and Foxglove get the link counters
  std::optional<LinkCounters> links;
  std::uint64_t links_version = 0;  // counts the changes of `links`
  bool with_images = false;  // a rendered run: camera images for the page and Foxglove
  bool with_learner = true;  // false: a stream with no learner (wmaze-sim): no learning, perception, learner channels
  std::vector<cv::Mat> frames;
  std::uint64_t frames_version = 0;
  std::vector<std::string> frames_jpeg;  // base64, encoded here (the io thread), not by the run
  std::vector<LearnerEvent> events;  // the last Store::kKeptEvents
  std::uint64_t events_serial = 0;

  mutable std::mutex stats_mutex;
  std::condition_variable client_seen;
  ServerStats counters;
  std::chrono::steady_clock::time_point first_page{};  // when the first page connected (under stats_mutex)

  void count(std::int64_t ServerStats::*field, std::int64_t n = 1) {
    const std::scoped_lock lock(stats_mutex);
    counters.*field += n;
    if (field == &ServerStats::pages && counters.pages == 1) first_page = std::chrono::steady_clock::now();
    if (field == &ServerStats::pages || field == &ServerStats::foxglove || field == &ServerStats::ready_pages) {
      client_seen.notify_all();
    }
  }

  void accept();
  void tick();
  void refresh();
  void take_episodes();
  bool take_links();
  void take_frames();
  bool take_events();
  [[nodiscard]] json state_json() const;
  void restart(json new_hello);  // on the io thread
};

// One connection slot: counted while the HTTP or WebSocket session holding it lives.
class Slot {
 public:
  explicit Slot(Server::Impl& s) : server_(&s) { ++server_->active; }
  Slot(Slot&& o) noexcept : server_(std::exchange(o.server_, nullptr)) {}
  Slot& operator=(Slot&&) = delete;
  Slot(const Slot&) = delete;
  ~Slot() {
    if (server_ != nullptr) --server_->active;
  }

 private:
  Server::Impl* server_;
};

struct Session : std::enable_shared_from_this<Session> {
  Session(tcp::socket socket, Server::Impl& owner, Slot held)
      : ws(std::move(socket)), server(owner), slot(std::move(held)) {}

  ~Session() {
    if (accepted && server.feed != nullptr) server.feed->add_viewer(-1);
  }

  websocket::stream<beast::tcp_stream> ws;
  Server::Impl& server;
  bool accepted = false;
  Slot slot;
  beast::flat_buffer in;
  std::deque<std::pair<std::shared_ptr<const std::string>, bool>> queue;  // message, binary
  bool writing = false;
  bool open = false;
  bool foxglove = false;
  // Page cursors.
  std::uint64_t seen_state = 0;
  std::uint64_t seen_trails = ~std::uint64_t{0};
  std::uint64_t seen_frames = 0;
  std::size_t episode_cursor = 0;
  // Foxglove subscriptions: subscription id -> channel id; what each has been sent.
  std::map<std::uint32_t, std::uint32_t> subscriptions;
  std::set<std::uint32_t> advertised;  // channel ids
  std::map<std::uint32_t, std::uint64_t> sent_version;
  std::map<std::uint32_t, std::size_t> sent_episodes;
  std::chrono::steady_clock::time_point last_scene{};
  std::chrono::steady_clock::time_point last_page_send{};
  static constexpr std::chrono::milliseconds kFullSpeedPeriod{95};

  void start(http::request<http::string_body> request) {
    foxglove = false;
    if (const auto it = request.find(http::field::sec_websocket_protocol); it != request.end()) {
      const std::string_view offered = it->value();
      foxglove = offered.find(foxglove::kSubprotocol) != std::string_view::npos;
    }
    beast::get_lowest_layer(ws).expires_never();
    websocket::stream_base::timeout t{};
    t.handshake_timeout = server.limits.http_timeout;
    t.idle_timeout = server.limits.ws_idle;
    t.keep_alive_pings = true;
    ws.set_option(t);
    ws.read_message_max(server.limits.max_message);
    const bool fox = foxglove;
    ws.set_option(websocket::stream_base::decorator([fox](websocket::response_type& res) {
      res.set(http::field::server, "wmaze-view");
      if (fox) res.set(http::field::sec_websocket_protocol, std::string(foxglove::kSubprotocol));
    }));
    ws.async_accept(request, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  void on_accept(beast::error_code ec) {
    if (ec) {
      server.count(&ServerStats::dropped);
      return;
    }
    open = true;
    accepted = true;
    if (server.feed != nullptr) server.feed->add_viewer(1);
    server.sessions.push_back(weak_from_this());
    if (foxglove) {
      server.count(&ServerStats::foxglove);
      send(std::make_shared<const std::string>(foxglove::server_info("wmaze view").dump()), false, true);
      advertise();
    } else {
      server.count(&ServerStats::pages);
      send(std::make_shared<const std::string>(server.hello_text), false, true);
    }
    read();
  }

  void read() {
    ws.async_read(in, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void drop() {
    if (!open) return;
    open = false;
    server.count(&ServerStats::dropped);
    beast::error_code ignored;
    beast::get_lowest_layer(ws).socket().shutdown(tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws).close();
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      // A clean close by the client is not a drop; garbage, a frame over the limit or a timeout is.
      if (ec == websocket::error::closed) {
        open = false;
      } else {
        drop();
      }
      return;
    }
    const std::string text = beast::buffers_to_string(in.data());
    in.consume(in.size());
    if (!ws.got_text()) {
      drop();  // neither client sends binary messages to this server
      return;
    }
    const json message = json::parse(text, nullptr, false);
    if (message.is_discarded() || !message.is_object()) {
      drop();
      return;
    }
    if (foxglove) {
      on_foxglove(message);
    } else {
      on_control(message);
    }
    if (open) read();
  }

  void on_control(const json& m) {
    Store* feed = server.feed;
    const std::string op = m.value("op", "");
    if (feed == nullptr) return;  // a replay has nothing to control on the server
    if (op == "pause") {
      feed->pause(true);
    } else if (op == "resume") {
      feed->pause(false);
    } else if (op == "step") {
      feed->single_step();
    } else if (op == "speed" && m.contains("moves_per_s") && m["moves_per_s"].is_number()) {
      feed->set_speed(m["moves_per_s"].get<double>());
    } else if (op == "move_platform" && m.contains("x_m") && m["x_m"].is_number() && m.contains("y_m") &&
               m["y_m"].is_number()) {
      feed->move_platform(m["x_m"].get<double>(), m["y_m"].get<double>());
    } else if (op == "ready") {
      server.count(&ServerStats::ready_pages);
    } else if (op == "ping") {
      send(std::make_shared<const std::string>(json{{"type", "pong"}, {"id", m.value("id", 0)}}.dump()), false, true);
    }
  }

  void on_foxglove(const json& m) {
    const std::string op = m.value("op", "");
    if (op == "subscribe" && m.contains("subscriptions") && m["subscriptions"].is_array()) {
      for (const json& s : m["subscriptions"]) {
        if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
            !s["channelId"].is_number_unsigned()) {
          continue;
        }
        const auto channel = s["channelId"].get<std::uint32_t>();
        if (!foxglove::known_channel(channel, server.with_links, server.with_images, server.with_learner)) continue;
        const auto id = s["id"].get<std::uint32_t>();
        subscriptions[id] = channel;
        sent_version[id] = 0;
        sent_episodes[id] = server.episodes.size() > 50 ? server.episodes.size() - 50 : 0;  // a recent history
      }
    } else if (op == "unsubscribe" && m.contains("subscriptionIds") && m["subscriptionIds"].is_array()) {
      for (const json& id : m["subscriptionIds"]) {
        if (id.is_number_unsigned()) subscriptions.erase(id.get<std::uint32_t>());
      }
    } else {
      send(std::make_shared<const std::string>(
               json{{"op", "status"}, {"level", 1}, {"message", "wmaze view: unsupported operation \"" + op + "\""}}.dump()),
           false, true);
    }
  }

  // Queues a message; `always` for the few that must arrive (hello, advertise). False when it was skipped.
  bool send(std::shared_ptr<const std::string> message, bool binary, bool always = false) {
    if (!open) return false;
    if (!always && queue.size() >= server.limits.max_queued) {
      server.count(&ServerStats::frames_skipped);
      return false;
    }
    queue.emplace_back(std::move(message), binary);
    if (!writing) write_next();
    return true;
  }

  void write_next() {
    if (queue.empty() || !open) {
      writing = false;
      return;
    }
    writing = true;
    ws.binary(queue.front().second);
    ws.async_write(net::buffer(*queue.front().first),
                   [self = shared_from_this()](beast::error_code ec, std::size_t) {
                     self->queue.pop_front();
                     if (ec) {
                       self->drop();
                       self->writing = false;
                       return;
                     }
                     self->server.count(&ServerStats::frames_sent);
                     self->write_next();
                   });
  }

  // Foxglove: advertises the channels of the run shown not advertised yet, unadvertises those it no longer has
  // (a stage of reproduce with or without links or images).
  void advertise() {
    const json all = foxglove::advertise(server.with_links, server.with_images, server.with_learner);
    std::set<std::uint32_t> now;
    json fresh = json::array();
    for (const json& c : all["channels"]) {
      const auto id = c["id"].get<std::uint32_t>();
      now.insert(id);
      if (!advertised.contains(id)) fresh.push_back(c);
    }
    json gone = json::array();
    for (const std::uint32_t id : advertised) {
      if (!now.contains(id)) gone.push_back(id);
    }
    std::erase_if(subscriptions, [&](const auto& s) { return !now.contains(s.second); });
    advertised = std::move(now);
    if (!gone.empty()) {
      send(std::make_shared<const std::string>(json{{"op", "unadvertise"}, {"channelIds", gone}}.dump()), false, true);
    }
    if (!fresh.empty()) {
      send(std::make_shared<const std::string>(json{{"op", "advertise"}, {"channels", fresh}}.dump()), false, true);
    }
  }

  // A new stage of the run (Server::restart): the page starts again from the new hello.
  void restart() {
    seen_state = 0;
    seen_trails = ~std::uint64_t{0};
    seen_frames = 0;
    episode_cursor = 0;
    for (auto& [id, n] : sent_episodes) n = 0;
    for (auto& [id, v] : sent_version) v = 0;
    if (foxglove) {
      advertise();
    } else {
      send(std::make_shared<const std::string>(server.hello_text), false, true);
    }
  }

  void on_tick() {
    if (!open) return;
    if (foxglove) {
      fox_tick();
    } else {
      page_tick();
    }
  }

  void page_tick() {
    if (!server.have_sample && server.episodes.size() == episode_cursor) return;
    const bool state_new = server.state_version != seen_state;
    const bool episodes_new = server.episodes.size() > episode_cursor;
    const bool trails_new = server.trails_version != seen_trails;
    const bool frames_new = server.frames_version != seen_frames && !server.frames_jpeg.empty();
    if (!state_new && !episodes_new && !trails_new && !frames_new) return;
    // A run going as fast as it can is drawn at 10 frames a second (the page): 10 updates a second, not 30, so
    // the browser (on the run's cores, often) parses a third as much. Paced, paused or over: every tick.
    const auto now = std::chrono::steady_clock::now();
    if (server.feed != nullptr && server.feed->speed() <= 0.0 && !server.feed->paused() && !server.feed->finished() &&
        now - last_page_send < kFullSpeedPeriod) {
      return;
    }
    if (!queue.empty()) {  // the page has not taken the last update: this one is skipped, the next has it all
      server.count(&ServerStats::frames_skipped);
      return;
    }
    json m = server.state;
    m["episodes_from"] = episode_cursor;
    json rows = json::array();
    constexpr std::size_t kMaxRows = 2000;  // a page that joins late catches up over a few updates
    const std::size_t end = std::min(server.episodes.size(), episode_cursor + kMaxRows);
    for (std::size_t i = episode_cursor; i < end; ++i) rows.push_back(episode_json(server.episodes[i]));
    m["episodes"] = rows;
    if (trails_new) {
      json t = json::array();
      for (const auto& trail : server.trails) t.push_back(trail_json(trail));
      m["recent_trails"] = t;
    }
    if (frames_new) m["frames_jpeg"] = server.frames_jpeg;
    m["sent_unix_ms"] = static_cast<std::int64_t>(unix_ns() / 1000000U);
    if (send(std::make_shared<const std::string>(m.dump()), false)) {
      last_page_send = now;
      if (frames_new) seen_frames = server.frames_version;
      seen_state = server.state_version;
      seen_trails = server.trails_version;
      episode_cursor = end;
    }
  }

  void fox_tick() {
    const std::uint64_t now = unix_ns();
    for (const auto& [id, channel] : subscriptions) {
      if (queue.size() >= server.limits.max_queued) {
        server.count(&ServerStats::frames_skipped);
        return;
      }
      std::string payload;
      switch (static_cast<foxglove::Channel>(channel)) {
        case foxglove::Channel::pose:
          if (server.have_sample && sent_version[id] != server.latest.version) {
            payload = foxglove::pose_message(server.latest, now);
          }
          break;
        case foxglove::Channel::scene: {
          // The scene is larger: at most five a second, and once for a replay.
          const auto t = std::chrono::steady_clock::now();
          const std::uint64_t version = server.have_sample ? server.latest.version : 1;
          if (sent_version[id] != version && t - last_scene >= std::chrono::milliseconds(200)) {
            payload = foxglove::scene_message(server.hello["scene"], server.have_sample ? &server.latest : nullptr,
                                              server.trails, now);
            last_scene = t;
            sent_version[id] = version;
            send(std::make_shared<const std::string>(foxglove::message_data(id, now, payload)), true);
          }
          continue;
        }
        case foxglove::Channel::learning: {
          std::size_t& next = sent_episodes[id];
          while (next < server.episodes.size() && queue.size() < server.limits.max_queued) {
            send(std::make_shared<const std::string>(foxglove::message_data(
                     id, now,
                     foxglove::learning_message(server.episodes[next], server.running_mean[next], next + 1, now))),
                 true);
            ++next;
          }
          continue;
        }
        case foxglove::Channel::perception:
          if (server.have_sample && sent_version[id] != server.latest.version) {
            payload = foxglove::perception_message(server.latest, server.bins_per_camera, now);
          }
          break;
        case foxglove::Channel::som:
          if (server.have_sample && sent_version[id] != server.latest.version) {
            payload = foxglove::som_message(server.latest, now);
          }
          break;
        case foxglove::Channel::camera:
          if (sent_version[id] != server.frames_version && !server.frames_jpeg.empty()) {
            for (std::size_t c = 0; c < server.frames_jpeg.size(); ++c) {
              send(std::make_shared<const std::string>(foxglove::message_data(
                       id, now, foxglove::camera_message(static_cast<int>(c), server.frames_jpeg[c], now))),
                   true);
            }
            sent_version[id] = server.frames_version;
          }
          continue;
        case foxglove::Channel::links:
          if (server.links && sent_version[id] != server.links_version) {
            if (send(std::make_shared<const std::string>(
                         foxglove::message_data(id, now, foxglove::links_message(*server.links, now))),
                     true)) {
              sent_version[id] = server.links_version;
            }
          }
          continue;
      }
      if (!payload.empty() &&
          send(std::make_shared<const std::string>(foxglove::message_data(id, now, payload)), true)) {
        sent_version[id] = server.latest.version;
      }
    }
  }
};

// Plain HTTP: the page's files, nothing else; an upgrade request becomes a Session.
struct HttpSession : std::enable_shared_from_this<HttpSession> {
  HttpSession(tcp::socket socket, Server::Impl& owner, Slot held)
      : stream(std::move(socket)), server(owner), slot(std::move(held)) {}

  beast::tcp_stream stream;
  Server::Impl& server;
  Slot slot;
  beast::flat_buffer buffer;
  std::optional<http::request_parser<http::string_body>> parser;
  std::shared_ptr<http::response<http::string_body>> response;

  void read() {
    parser.emplace();
    parser->header_limit(8192);
    parser->body_limit(8192);
    stream.expires_after(server.limits.http_timeout);
    http::async_read(stream, buffer, *parser,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      if (ec != http::error::end_of_stream) server.count(&ServerStats::dropped);  // garbage, too large, too slow
      beast::error_code ignored;
      stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
      return;
    }
    http::request<http::string_body> request = parser->release();
    if (websocket::is_upgrade(request)) {
      std::make_shared<Session>(stream.release_socket(), server, std::move(slot))->start(std::move(request));
      return;
    }
    respond(request);
  }

  void respond(const http::request<http::string_body>& request) {
    response = std::make_shared<http::response<http::string_body>>();
    response->version(request.version());
    response->set(http::field::server, "wmaze-view");
    response->set(http::field::cache_control, "no-store");
    response->keep_alive(request.keep_alive());
    const std::string target(request.target());
    const auto plain = [&](http::status status, const std::string& body) {
      response->result(status);
      response->set(http::field::content_type, "text/plain; charset=utf-8");
      response->body() = body;
    };
    std::string path = target.substr(0, target.find('?'));
    if (request.method() != http::verb::get && request.method() != http::verb::head) {
      plain(http::status::method_not_allowed, "only GET\n");
    } else if (path.find("..") != std::string::npos || path.find('\\') != std::string::npos ||
               path.find('%') != std::string::npos || path.empty() || path.front() != '/') {
      plain(http::status::bad_request, "refused: only the view's own files are served\n");
    } else {
      if (path == "/") path = "/index.html";
      const Asset* found = nullptr;
      for (const Asset& a : page_assets()) {
        if (a.path == path) found = &a;
      }
      if (found == nullptr) {
        plain(http::status::not_found, "not found\n");
      } else {
        response->result(http::status::ok);
        response->set(http::field::content_type, std::string(found->content_type));
        response->body() = request.method() == http::verb::head ? std::string() : std::string(found->bytes);
      }
    }
    response->prepare_payload();
    http::async_write(stream, *response, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec || !self->response->keep_alive()) {
        beast::error_code ignored;
        self->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      self->read();
    });
  }
};

void Server::Impl::accept() {
  acceptor->async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec) {
      if (ec != net::error::operation_aborted) accept();
      return;
    }
    if (active >= limits.max_connections) {
      count(&ServerStats::refused);
      beast::error_code ignored;
      socket.close(ignored);
    } else {
      count(&ServerStats::connections);
      std::make_shared<HttpSession>(std::move(socket), *this, Slot(*this))->read();
    }
    accept();
  });
}

// New episodes, each with the running mean over the last ten episodes of the same trial and phase.
void Server::Impl::take_episodes() {
  const std::size_t before = episodes.size();
  feed->copy_episodes(before, episodes);
  for (std::size_t i = before; i < episodes.size(); ++i) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t j = i + 1; j-- > 0 && n < 10;) {
      if (episodes[j].cell != episodes[i].cell || episodes[j].trial != episodes[i].trial ||
          episodes[j].phase != episodes[i].phase) {
        break;
      }
      sum += episodes[j].moves;
      ++n;
    }
    running_mean.push_back(n > 0 ? sum / n : 0.0);
  }
}

// The link counters, when they changed (true then).
bool Server::Impl::take_links() {
  std::optional<LinkCounters> now_links = feed->links();
  const auto same = [](const LinkCounters& a, const LinkCounters& b) {
    return a.frames == b.frames && a.rejected == b.rejected && a.reconnects == b.reconnects && a.ir == b.ir &&
           a.ir_events == b.ir_events && a.sonar_m == b.sonar_m;
  };
  const bool links_new = now_links.has_value() && (!links || !same(*links, *now_links));
  if (links_new) {
    links = std::move(now_links);
    ++links_version;
  }
  return links_new;
}

// New camera frames, as base64 JPEG.
void Server::Impl::take_frames() {
  if (!feed->copy_frames_if_newer(frames_version, frames, frames_version)) return;
  frames_jpeg.clear();
  std::vector<unsigned char> jpeg;
  for (const cv::Mat& f : frames) {
    jpeg.clear();
    if (!f.empty() && codecs::imencode(".jpg", f, jpeg, {cv::IMWRITE_JPEG_QUALITY, 70})) {
      frames_jpeg.push_back(foxglove::base64(std::string_view(reinterpret_cast<const char*>(jpeg.data()), jpeg.size())));
    }
  }
}

// New learner events (the last kKeptEvents kept); true when there were any.
bool Server::Impl::take_events() {
  const std::uint64_t serial_before = events_serial;
  events_serial = feed->copy_events(events_serial, events);
  if (events.size() > Store::kKeptEvents) events.erase(events.begin(), events.end() - Store::kKeptEvents);
  return events_serial != serial_before;
}

// The page's "state" message: the run's controls, the latest sample, the last events and the links.
json Server::Impl::state_json() const {
  json s = {{"type", "state"},
            {"paused", feed->paused()},
            {"speed", feed->speed()},
            {"finished", feed->finished()},
            {"episodes_done", episodes.size()},
            {"notice", feed->last_notice()}};
  if (have_sample) {
    const LiveSample& l = latest;
    s["version"] = l.version;
    s["published_unix_ms"] = l.published_unix_ms;
    s["cell"] = l.cell;
    s["trial"] = l.trial;
    s["phase"] = l.phase;
    s["episode"] = l.episode;
    s["step"] = l.step;
    s["pose"] = {l.pose.x_m, l.pose.y_m, l.pose.heading_rad};
    s["trail"] = trail_json(l.trail);
    s["perception"] = l.perception;
    s["node"] = l.node;
    s["state"] = l.state;
    s["action"] = l.action;
    s["greedy"] = l.greedy;
    s["value"] = l.value;
    s["platform"] = {l.platform_x_m, l.platform_y_m};
    if (l.clock_ms >= 0) s["clock_ms"] = l.clock_ms;
    if (l.trace_length >= 0) {
      s["learner"] = {{"trace_length", l.trace_length}, {"td_error", std::isfinite(l.td_error) ? json(l.td_error) : json()},
                      {"forgetting", std::isfinite(l.forgetting) ? json(l.forgetting) : json()}};
    }
  }
  if (!events.empty()) {
    json list = json::array();
    constexpr std::size_t kShown = 20;
    for (std::size_t i = events.size() > kShown ? events.size() - kShown : 0; i < events.size(); ++i) {
      const LearnerEvent& e = events[i];
      list.push_back({{"serial", e.serial}, {"trial", e.trial}, {"phase", e.phase}, {"episode", e.episode},
                      {"step", e.step}, {"kind", e.kind}, {"text", e.text}});
    }
    s["events"] = list;
    s["events_total"] = events_serial;
  }
  if (links) {
    json sonar = json::array();
    for (const float r : links->sonar_m) sonar.push_back(std::isfinite(r) ? json(r) : json(nullptr));
    s["links"] = {{"frames", links->frames},       {"pioneer_frames", links->pioneer_frames},
                  {"ir_frames", links->ir_frames}, {"rejected", links->rejected},
                  {"reconnects", links->reconnects}, {"sonar_m", sonar},
                  {"ir", links->ir},               {"ir_events", links->ir_events}};
  }
  return s;
}

// Takes what the run published since the last tick: the latest sample, new episodes, the recent trails, and
// rebuilds the state message when anything it shows changed.
void Server::Impl::refresh() {
  if (feed == nullptr) return;
  if (feed->copy_sample_if_newer(have_sample ? latest.version : 0, latest)) {
    have_sample = true;
  }
  const std::size_t before = episodes.size();
  take_episodes();
  trails_version = feed->copy_recent_trails(trails_version, trails);
  const bool links_new = take_links();
  take_frames();
  const bool events_new = take_events();
  const std::uint64_t version = (have_sample ? latest.version : 0) * 4 + (feed->paused() ? 1 : 0) +
                                (feed->finished() ? 2 : 0);
  if (version != built_from || episodes.size() != before || links_new || events_new) {
    built_from = version;
    ++state_version;
    state = state_json();
  }
}

void Server::Impl::restart(json new_hello) {
  new_hello["type"] = "hello";
  hello = std::move(new_hello);
  hello_text = hello.dump();
  latest = LiveSample{};
  have_sample = false;
  episodes.clear();
  running_mean.clear();
  trails.clear();
  trails_version = 0;
  links.reset();
  events.clear();
  events_serial = 0;
  with_links = hello.value("links", false);
  with_images = hello.value("images", false);
  with_learner = hello.value("learner", true);
  frames.clear();
  frames_jpeg.clear();
  state = json();
  built_from = ~std::uint64_t{0};
  ++state_version;
  for (const auto& w : sessions) {
    if (auto session = w.lock(); session && session->open) session->restart();
  }
}

void Server::Impl::tick() {
  refresh();
  std::vector<std::shared_ptr<Session>> live;
  std::erase_if(sessions, [&](const std::weak_ptr<Session>& w) {
    auto s = w.lock();
    if (!s || !s->open) return true;
    live.push_back(std::move(s));
    return false;
  });
  for (const auto& s : live) s->on_tick();
  timer->expires_after(limits.tick);
  timer->async_wait([this](beast::error_code ec) {
    if (!ec) tick();
  });
}

Server::Server(const Endpoint& endpoint, json hello, Store* feed, const Limits& limits)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.limits = limits;
  s.feed = feed;
  hello["type"] = "hello";
  s.with_links = hello.value("links", false);
  s.with_images = hello.value("images", false);
  s.with_learner = hello.value("learner", true);
  if (hello.contains("scene") && hello["scene"].contains("bins_per_camera")) {
    s.bins_per_camera = hello["scene"]["bins_per_camera"];
  }
  s.hello = std::move(hello);
  s.hello_text = s.hello.dump();
  s.host = endpoint.host;
  const std::string where = endpoint.host + ":" + std::to_string(endpoint.port);
  try {
    tcp::resolver resolver(*s.io);
    const auto results = resolver.resolve(endpoint.host, std::to_string(endpoint.port));
    const tcp::endpoint at = *results.begin();
    s.acceptor->open(at.protocol());
    s.acceptor->set_option(net::socket_base::reuse_address(true));
    s.acceptor->bind(at);
    s.acceptor->listen(net::socket_base::max_listen_connections);
    s.port = s.acceptor->local_endpoint().port();
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error("--view " + where + ": cannot listen there (" + e.code().message() + ")");
  }
  s.accept();
  s.tick();
  s.thread = std::thread([&s] { s.io->run(); });
}

Server::~Server() {
  impl_->io->stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::uint16_t Server::port() const { return impl_->port; }

std::string Server::url() const {
  const std::string& h = impl_->host;
  const std::string host = h.find(':') != std::string::npos ? "[" + h + "]" : h;
  return "http://" + host + ":" + std::to_string(impl_->port) + "/";
}

bool Server::wait_for_client(std::chrono::milliseconds timeout) {
  // A page counts once it has drawn the run's first state ("ready"), so that its start-up (parsing, layout, the
  // first paint) is not in the run; a client that never says so counts 2 s after it connected.
  constexpr auto kReadyGrace = std::chrono::seconds(2);
  const auto end = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lock(impl_->stats_mutex);
  const auto ready = [&] {
    const ServerStats& c = impl_->counters;
    return c.ready_pages + c.foxglove > 0 ||
           (c.pages > 0 && std::chrono::steady_clock::now() - impl_->first_page >= kReadyGrace);
  };
  while (!ready()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= end) return false;
    impl_->client_seen.wait_for(lock, std::min<std::chrono::steady_clock::duration>(end - now, std::chrono::milliseconds(100)));
  }
  return true;
}

ServerStats Server::stats() const {
  const std::scoped_lock lock(impl_->stats_mutex);
  return impl_->counters;
}

void Server::restart(json hello) {
  std::promise<void> done;
  net::post(*impl_->io, [&] {
    impl_->restart(std::move(hello));
    done.set_value();
  });
  done.get_future().wait();
}

void Server::flush(std::chrono::milliseconds timeout) {
  // Three ticks: the last sample is taken, sent, and written out.
  std::this_thread::sleep_for(std::min(timeout, impl_->limits.tick * 3));
}

}  // namespace wmaze::view
