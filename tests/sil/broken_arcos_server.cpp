// wmaze_broken_arcos: a test double of a Pioneer on a pty that breaks one ARCOS rule, chosen by --break, so the
// conformance suite (wmaze-proto conform) can be shown to catch each fault. It is the firmware's arcos::Server
// unchanged (host port: plain drive, encoders and sonar, kinematics integrated here) behind an input and an output
// stage that do the breaking; with --break none it is a conforming server.
#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "firmware/core/arcos/server.hpp"
#include "firmware/ports/host/plain_devices.hpp"
#include "sim/devices/pty.hpp"
#include "wmaze/protocol/protocol.hpp"

namespace {

namespace wp = wmaze::protocol;
namespace hal = wmaze::hal;
using wmaze::firmware::arcos::Server;

enum class Break {
  kNone,
  kSipPeriod,           // only every other SIP goes out (200 ms; CONFIG still says 100)
  kConfigOversized,     // CONFIG padded to a byte count of 228 (> 204: every receiver drops it)
  kConfigLikeP3dx,      // CONFIG padded to a byte count of 137, as a real P3DX-SH sends it (not a fault: a deviation)
  kNoWatchdog,          // a PULSE injected every 500 ms keeps the watchdog fed
  kStaleStream,         // an ENCODER stream left on survives CLOSE and the next OPEN
  kNoResync,            // garbage makes the receiver deaf for 1.5 s
  kNoInterbyteTimeout,  // a frame cut short is waited for forever
  kBadChecksumAccepted, // a frame with a wrong checksum is acted on
};

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

// The UART the server sees: reads come from the input stage's queue, writes go through the output stage.
class DoubleUart final : public hal::Uart {
 public:
  DoubleUart(int fd, Break rule) : fd_(fd), rule_(rule) {}
  std::deque<std::uint8_t>& to_server() { return to_server_; }

 private:
  std::size_t do_read(std::span<std::uint8_t> out) override {
    std::size_t n = 0;
    while (n < out.size() && !to_server_.empty()) {
      out[n++] = to_server_.front();
      to_server_.pop_front();
    }
    return n;
  }
  std::size_t do_write(std::span<const std::uint8_t> frame) override {
    // Link::send writes one whole frame per call.
    if (frame.size() >= 4 && (frame[3] == wp::packet::kSipStopped || frame[3] == wp::packet::kSipMoving) &&
        rule_ == Break::kSipPeriod && (sips_++ % 2) == 1)
      return frame.size();
    if (frame.size() >= 4 && frame[3] == wp::packet::kConfig &&
        (rule_ == Break::kConfigOversized || rule_ == Break::kConfigLikeP3dx)) {
      const std::uint8_t count = rule_ == Break::kConfigOversized ? 228 : 137;
      std::vector<std::uint8_t> big(frame.begin(), frame.end() - 2);
      big.resize(3u + count - 2u, 0);  // FA FB count, then ID + payload; the checksum follows
      big[2] = count;
      const std::uint16_t sum = wp::checksum(std::span<const std::uint8_t>(big.data() + 3, big.size() - 3));
      big.push_back(static_cast<std::uint8_t>(sum >> 8));
      big.push_back(static_cast<std::uint8_t>(sum & 0xFF));
      put(big);
      return frame.size();
    }
    put(frame);
    return frame.size();
  }
  std::uint32_t do_dropped() const override { return 0; }
  void put(std::span<const std::uint8_t> bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else if (n < 0 && errno == EAGAIN) {
        // A client slow to read (a loaded machine): wait for room a while, as a UART's sender would, then drop.
        pollfd p{fd_, POLLOUT, 0};
        if (::poll(&p, 1, 200) <= 0) return;
      } else {
        return;
      }
    }
  }

  int fd_;
  Break rule_;
  std::deque<std::uint8_t> to_server_;
  std::uint64_t sips_ = 0;
};

// The receiver in front of the server: the shared frame decoder with a 100 ms inter-byte timeout (board time), which
// passes the good frames on and breaks its rule.
class InputStage {
 public:
  InputStage(Break rule, DoubleUart& uart, const Server& server) : rule_(rule), uart_(uart), server_(server) {}

  void feed(std::span<const std::uint8_t> bytes, std::uint32_t now_ms) {
    last_byte_ms_ = now_ms;
    for (std::uint8_t b : bytes) {
      unreported_.push_back(b);
      decoder_.feed(b, [&](const wp::DecoderEvent& e) { on_event(e, now_ms); });
    }
  }

  void tick(std::uint32_t now_ms) {
    if (rule_ != Break::kNoInterbyteTimeout && !decoder_.idle() && now_ms - last_byte_ms_ >= 100)
      decoder_.finish([&](const wp::DecoderEvent& e) { on_event(e, now_ms); });
    const bool open = server_.link().is_open();
    if (rule_ == Break::kNoWatchdog && open && now_ms - last_inject_ms_ >= 500) {
      inject_int(wp::command::kPulse, -1);
      last_inject_ms_ = now_ms;
    }
    if (rule_ == Break::kStaleStream) {
      if (open && !was_open_ && encoder_left_on_) inject_int(wp::command::kEncoder, 2);
      was_open_ = open;
    }
  }

 private:
  void inject_int(std::uint8_t command, std::int32_t value) {
    std::array<std::uint8_t, wp::kMaxFrameBytes> buf{};
    const std::size_t n = value < 0 ? wp::encode_command(command, buf) : wp::encode_int_command(command, value, buf);
    uart_.to_server().insert(uart_.to_server().end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  }

  void on_event(const wp::DecoderEvent& e, std::uint32_t now_ms) {
    const std::size_t n = std::min(e.bytes, unreported_.size());
    std::vector<std::uint8_t> bytes(unreported_.begin(), unreported_.begin() + static_cast<std::ptrdiff_t>(n));
    unreported_.erase(unreported_.begin(), unreported_.begin() + static_cast<std::ptrdiff_t>(n));
    if (e.kind == wp::DecoderEvent::Kind::kRejected) {
      if (e.cause == wp::RejectCause::kGarbage && rule_ == Break::kNoResync) deaf_until_ms_ = now_ms + 1500;
      if (e.cause == wp::RejectCause::kBadChecksum && rule_ == Break::kBadChecksumAccepted && bytes.size() >= 6) {
        // Take the first frame of the span as if its checksum were right.
        const std::size_t len = std::min<std::size_t>(bytes.size(), 3u + bytes[2]);
        std::vector<std::uint8_t> fixed(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(len));
        const std::uint16_t sum = wp::checksum(std::span<const std::uint8_t>(fixed.data() + 3, len - 5));
        fixed[len - 2] = static_cast<std::uint8_t>(sum >> 8);
        fixed[len - 1] = static_cast<std::uint8_t>(sum & 0xFF);
        uart_.to_server().insert(uart_.to_server().end(), fixed.begin(), fixed.end());
      }
      return;
    }
    if (static_cast<std::int32_t>(deaf_until_ms_ - now_ms) > 0) return;
    const wp::FrameView frame(bytes);
    if (rule_ == Break::kStaleStream && server_.link().is_open()) {
      const wp::CommandMessage m = wp::decode_command(frame);
      if (frame.id() == wp::command::kEncoder) encoder_left_on_ = m.int_value() >= 2;
    }
    uart_.to_server().insert(uart_.to_server().end(), bytes.begin(), bytes.end());
  }

  Break rule_;
  DoubleUart& uart_;
  const Server& server_;
  wp::FrameDecoder decoder_;
  std::vector<std::uint8_t> unreported_;
  std::uint32_t last_byte_ms_ = 0;
  std::uint32_t last_inject_ms_ = 0;
  std::uint32_t deaf_until_ms_ = 0;
  bool was_open_ = false;
  bool encoder_left_on_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wmaze_broken_arcos - a Pioneer test double on a pty that breaks one ARCOS rule (for wmaze-proto conform's tests)"};
  std::string link, rule_name = "none";
  double speed = 1.0;
  app.add_option("--link", link, "Symlink to the pty the client opens")->required();
  const std::map<std::string, Break> rules{{"none", Break::kNone},
                                           {"sip-period", Break::kSipPeriod},
                                           {"config-oversized", Break::kConfigOversized},
                                           {"config-like-p3dx", Break::kConfigLikeP3dx},
                                           {"no-watchdog", Break::kNoWatchdog},
                                           {"stale-stream", Break::kStaleStream},
                                           {"no-resync", Break::kNoResync},
                                           {"no-interbyte-timeout", Break::kNoInterbyteTimeout},
                                           {"bad-checksum-accepted", Break::kBadChecksumAccepted}};
  app.add_option("--break", rule_name, "The rule to break")->check(CLI::IsMember(rules))->capture_default_str();
  app.add_option("--speed", speed, "Board time runs this many times real time")->check(CLI::Range(0.1, 100.0));
  CLI11_PARSE(app, argc, argv);
  const Break rule = rules.at(rule_name);

  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  wmaze::sim::Pty pty;
  try {
    pty.open(link);
  } catch (const std::exception& e) {
    std::cerr << "wmaze_broken_arcos: " << e.what() << '\n';
    return 2;
  }

  DoubleUart uart(pty.master_fd(), rule);
  wmaze::firmware::host::PlainDrive drive;
  wmaze::firmware::host::PlainEncoders encoders;
  wmaze::firmware::host::PlainSonar sonar;
  for (std::uint8_t d = 0; d < 16; ++d) sonar.set_range(d, static_cast<std::uint16_t>(1000 + 100 * d));
  Server server({uart, drive, encoders, sonar});
  InputStage input(rule, uart, server);

  const auto start = std::chrono::steady_clock::now();
  double left_ticks = 0.0, right_ticks = 0.0;
  std::uint32_t last_ms = 0;
  std::array<std::uint8_t, 256> buf{};
  while (g_stop == 0) {
    pollfd p{pty.master_fd(), POLLIN, 0};
    ::poll(&p, 1, 1);
    const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const auto now_ms = static_cast<std::uint32_t>(wall_ms * speed);
    for (;;) {
      const ssize_t n = ::read(pty.master_fd(), buf.data(), buf.size());
      if (n <= 0) break;
      input.feed(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), now_ms);
    }
    input.tick(now_ms);
    // The drive follows its command exactly; 128 ticks per mm (docs/arcos.md §5.1).
    const double dt_s = static_cast<double>(now_ms - last_ms) * 0.001;
    last_ms = now_ms;
    if (drive.enabled()) {
      left_ticks += drive.commanded().left_mm_s * dt_s * 128.0;
      right_ticks += drive.commanded().right_mm_s * dt_s * 128.0;
    }
    encoders.set({static_cast<std::int32_t>(static_cast<std::int64_t>(left_ticks)),
                  static_cast<std::int32_t>(static_cast<std::int64_t>(right_ticks))});
    server.tick(now_ms);
  }
  return 0;
}
