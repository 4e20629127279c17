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

}  // namespace

int run_sniff(const SniffOptions& o, const std::function<void(const Json&)>& out) {
  asio::io_context io;
  io::SerialPort device(io);
  device.open(o.device, o.baud);
  ClientPty pty(o.link);
  asio::posix::stream_descriptor client(io, pty.master);  // owns the master from here

  const auto start = Clock::now();
  std::size_t events = 0;
  int exit_code = 0;
  bool stopping = false;
  auto stop = [&](int code) {
    if (stopping) return;
    stopping = true;
    exit_code = code;
    io.stop();
  };
  auto sink_for = [&](const char* dir) {
    return [&, dir](const Json& event) {
      Json j;
      j["t"] = std::chrono::duration<double>(Clock::now() - start).count();
      j["dir"] = dir;
      j.update(event);
      out(j);
      if (o.max_events > 0 && ++events >= o.max_events) stop(0);
    };
  };
  CaptureDecoder from_client(Direction::kHost, sink_for("host->device"));
  CaptureDecoder from_device(Direction::kRobot, sink_for("device->host"));
  Clock::time_point client_last{}, device_last{};

  // With no client reading, the pty's buffer fills: what does not fit is dropped (and counted), never waited for.
  ::fcntl(pty.master, F_SETFL, ::fcntl(pty.master, F_GETFL) | O_NONBLOCK);
  std::uint64_t dropped_to_client = 0;
  auto write_client = [&](std::span<const std::uint8_t> bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(pty.master, bytes.data() + done, bytes.size() - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else {
        dropped_to_client += bytes.size() - done;
        return;
      }
    }
  };

  out(Json{{"sniff", {{"client_link", o.link}, {"pty", pty.slave_name}, {"device", o.device}}}});

  device.start_reading(
      [&](std::span<const std::uint8_t> bytes) {
        write_client(bytes);  // unchanged, before decoding
        device_last = Clock::now();
        from_device.feed(bytes);
      },
      [&](const std::error_code& ec) {
        out(Json{{"t", std::chrono::duration<double>(Clock::now() - start).count()},
                 {"event", "device closed"},
                 {"reason", ec.message()}});
        stop(1);
      });

  std::array<std::uint8_t, 512> buffer{};
  std::function<void()> read_client = [&] {
    client.async_read_some(asio::buffer(buffer), [&](const std::error_code& ec, std::size_t n) {
      if (n > 0) {
        device.write(std::span<const std::uint8_t>(buffer.data(), n));
        client_last = Clock::now();
        from_client.feed(std::span<const std::uint8_t>(buffer.data(), n));
      }
      if (ec) {
        if (ec == asio::error::operation_aborted) return;
        // EIO would mean no slave at all; we hold one, so this is a real error.
        out(Json{{"event", "client pty error"}, {"reason", ec.message()}});
        stop(1);
        return;
      }
      read_client();
    });
  };
  read_client();

  // Inter-byte gaps: a frame left half-way for gap_ms is reported truncated (ARIA's receiver does the same).
  asio::steady_timer gap_timer(io);
  const auto tick = std::chrono::milliseconds(o.gap_ms > 0 ? std::max(5, o.gap_ms / 4) : 100);
  std::function<void()> check_gaps = [&] {
    gap_timer.expires_after(tick);
    gap_timer.async_wait([&](const std::error_code& ec) {
      if (ec) return;
      const auto now = Clock::now();
      const auto gap = std::chrono::milliseconds(o.gap_ms);
      if (o.gap_ms > 0 && !from_client.idle() && now - client_last >= gap) from_client.finish();
      if (o.gap_ms > 0 && !from_device.idle() && now - device_last >= gap) from_device.finish();
      if (o.duration_s > 0.0 && std::chrono::duration<double>(now - start).count() >= o.duration_s) {
        stop(0);
        return;
      }
      check_gaps();
    });
  };
  check_gaps();

  asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const std::error_code& ec, int) {
    if (!ec) stop(0);
  });

  io.run();
  from_client.finish();
  from_device.finish();
  if (o.summary) {
    auto counters = [](const protocol::DecoderCounters& c) {
      Json s;
      s["frames"] = c.frames;
      s["frame_bytes"] = c.frame_bytes;
      Json rejected = Json::object();
      for (std::size_t i = 0; i < protocol::kRejectCauseCount; ++i) {
        const auto cause = static_cast<protocol::RejectCause>(i);
        rejected[protocol::reject_cause_name(cause)] = {{"spans", c.spans(cause)}, {"bytes", c.bytes(cause)}};
      }
      s["rejected"] = std::move(rejected);
      return s;
    };
    out(Json{{"summary",
              {{"host->device", counters(from_client.counters())},
               {"device->host", counters(from_device.counters())},
               {"dropped_to_client", dropped_to_client}}}});
  }
  device.close();
  return exit_code;
}

}  // namespace wmaze::proto
