// proto::sniff: Asio reads both ends; each direction has its own CaptureDecoder, so a frame split across reads or a
// corrupt span on one side never mixes with the other.
#include "sniff.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <memory>

#include <asio/posix/stream_descriptor.hpp>
#include <asio/signal_set.hpp>
#include <asio/steady_timer.hpp>

#include "capture.hpp"
#include "io/serial_port.hpp"

namespace wmaze::proto {

namespace {

using Clock = std::chrono::steady_clock;

// The client's end: a new pty in raw mode whose slave stays open here, so the master never reads EIO between one
// client and the next (the same care as wmaze-sim's ptys, docs/arcos.md §7.15).
struct ClientPty {
  int master = -1;
  int slave = -1;
  std::string slave_name;
  std::string link;

  explicit ClientPty(const std::string& link_path) : link(link_path) {
    master = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0)
      throw io::IoError(std::string("sniff: cannot create a pty: ") + std::strerror(errno));
    const char* name = ::ptsname(master);
    if (name == nullptr) throw io::IoError(std::string("sniff: ptsname: ") + std::strerror(errno));
    slave_name = name;
    slave = ::open(name, O_RDWR | O_NOCTTY);
    if (slave < 0) throw io::IoError("sniff: cannot open " + slave_name + ": " + std::strerror(errno));
    termios tio{};
    ::tcgetattr(slave, &tio);
    ::cfmakeraw(&tio);
    ::tcsetattr(slave, TCSANOW, &tio);
    // The link appears whole or not at all: a symlink made beside it, then renamed over it.
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(fs::symlink_status(link_path, ec)) && !fs::is_symlink(fs::symlink_status(link_path, ec)))
      throw io::IoError("sniff --link " + link_path + ": exists and is not a symlink (not replaced)");
    const std::string temporary = link_path + ".new";
    fs::remove(temporary, ec);
    fs::create_symlink(slave_name, temporary, ec);
    if (!ec) fs::rename(temporary, link_path, ec);
    if (ec) throw io::IoError("sniff --link " + link_path + ": " + ec.message());
  }
  ~ClientPty() {
    std::error_code ec;
    if (!link.empty() && std::filesystem::is_symlink(std::filesystem::symlink_status(link, ec)) &&
        std::filesystem::read_symlink(link, ec) == slave_name)
      std::filesystem::remove(link, ec);
    if (slave >= 0) ::close(slave);
  }
  ClientPty(const ClientPty&) = delete;
  ClientPty& operator=(const ClientPty&) = delete;
};

// One sniffing session: the device, the client's pty, a decoder per direction, and the timers; run() returns the
// exit code once a stop condition (max events, duration, a signal, an end closing) is met.
class Session {
 public:
  Session(const SniffOptions& o, const std::function<void(const Json&)>& out)
      : o_(o), out_(out), pty_(o.link), client_(io_, pty_.master),  // the descriptor owns the master
        start_(Clock::now()),
        from_client_(Direction::kHost, sink_for("host->device")),
        from_device_(Direction::kRobot, sink_for("device->host")),
        gap_timer_(io_),
        signals_(io_, SIGINT, SIGTERM) {
    // With no client reading, the pty's buffer fills: what does not fit is dropped (and counted), never waited for.
    ::fcntl(pty_.master, F_SETFL, ::fcntl(pty_.master, F_GETFL) | O_NONBLOCK);
  }

  int run() {
    out_(Json{{"sniff", {{"client_link", o_.link}, {"pty", pty_.slave_name}, {"device", o_.device}}}});
    read_device();
    read_client();
    check_gaps();
    signals_.async_wait([this](const std::error_code& ec, int) {
      if (!ec) stop(0);
    });
    io_.run();
    from_client_.finish();
    from_device_.finish();
    if (o_.summary) {
      out_(Json{{"summary",
                 {{"host->device", counters_json(from_client_.counters())},
                  {"device->host", counters_json(from_device_.counters())},
                  {"dropped_to_client", dropped_to_client_}}}});
    }
    device_.close();
    return exit_code_;
  }

 private:
  // The device is opened before the pty is made (a device that cannot be opened leaves no link behind).
  struct OpenedPort : io::SerialPort {
    OpenedPort(asio::io_context& io, const SniffOptions& o) : io::SerialPort(io) { open(o.device, o.baud); }
  };

  [[nodiscard]] double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  void stop(int code) {
    if (stopping_) return;
    stopping_ = true;
    exit_code_ = code;
    io_.stop();
  }

  CaptureDecoder::Sink sink_for(const char* dir) {
    return [this, dir](const Json& event) {
      Json j;
      j["t"] = seconds();
      j["dir"] = dir;
      j.update(event);
      out_(j);
      if (o_.max_events > 0 && ++events_ >= o_.max_events) stop(0);
    };
  }

  void write_client(std::span<const std::uint8_t> bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(pty_.master, bytes.data() + done, bytes.size() - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else {
        dropped_to_client_ += bytes.size() - done;
        return;
      }
    }
  }

  void read_device() {
    device_.start_reading(
        [this](std::span<const std::uint8_t> bytes) {
          write_client(bytes);  // unchanged, before decoding
          device_last_ = Clock::now();
          from_device_.feed(bytes);
        },
        [this](const std::error_code& ec) {
          out_(Json{{"t", seconds()}, {"event", "device closed"}, {"reason", ec.message()}});
          stop(1);
        });
  }

  void read_client() {
    client_.async_read_some(asio::buffer(buffer_), [this](const std::error_code& ec, std::size_t n) {
      if (n > 0) {
        device_.write(std::span<const std::uint8_t>(buffer_.data(), n));
        client_last_ = Clock::now();
        from_client_.feed(std::span<const std::uint8_t>(buffer_.data(), n));
      }
      if (ec) {
        if (ec == asio::error::operation_aborted) return;
        // EIO would mean no slave at all; we hold one, so this is a real error.
        out_(Json{{"event", "client pty error"}, {"reason", ec.message()}});
        stop(1);
        return;
      }
      read_client();
    });
  }

  // Inter-byte gaps: a frame left half-way for gap_ms is reported truncated (ARIA's receiver does the same).
  void check_gaps() {
    const auto tick = std::chrono::milliseconds(o_.gap_ms > 0 ? std::max(5, o_.gap_ms / 4) : 100);
    gap_timer_.expires_after(tick);
    gap_timer_.async_wait([this](const std::error_code& ec) {
      if (ec) return;
      const auto now = Clock::now();
      const auto gap = std::chrono::milliseconds(o_.gap_ms);
      if (o_.gap_ms > 0 && !from_client_.idle() && now - client_last_ >= gap) from_client_.finish();
      if (o_.gap_ms > 0 && !from_device_.idle() && now - device_last_ >= gap) from_device_.finish();
      if (o_.duration_s > 0.0 && std::chrono::duration<double>(now - start_).count() >= o_.duration_s) {
        stop(0);
        return;
      }
      check_gaps();
    });
  }

  const SniffOptions& o_;
  const std::function<void(const Json&)>& out_;
  asio::io_context io_;
  OpenedPort device_{io_, o_};
  ClientPty pty_;
  asio::posix::stream_descriptor client_;
  Clock::time_point start_;
  std::size_t events_ = 0;
  int exit_code_ = 0;
  bool stopping_ = false;
  CaptureDecoder from_client_;
  CaptureDecoder from_device_;
  Clock::time_point client_last_{}, device_last_{};
  std::uint64_t dropped_to_client_ = 0;
  std::array<std::uint8_t, 512> buffer_{};
  asio::steady_timer gap_timer_;
  asio::signal_set signals_;
};

}  // namespace

int run_sniff(const SniffOptions& o, const std::function<void(const Json&)>& out) { return Session(o, out).run(); }

}  // namespace wmaze::proto
