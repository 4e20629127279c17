// proto::LinkProbe: a client end of an ARCOS-framed link for tools that judge the other end (wmaze-proto conform).
// Unlike robot::LinkSession it hides nothing: it writes exactly the bytes it is given (garbage, bad checksums, cut
// frames), and keeps every frame and every rejected span it receives with the wall time it was read at.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <asio/io_context.hpp>

#include "capture.hpp"
#include "io/serial_port.hpp"
#include "packet_json.hpp"
#include "wmaze/protocol/frame_decoder.hpp"

namespace wmaze::proto {

using ProbeClock = std::chrono::steady_clock;

struct ReceivedFrame {
  ProbeClock::time_point at;
  std::vector<std::uint8_t> bytes;  // the whole frame, FA FB to checksum
  [[nodiscard]] std::uint8_t id() const { return bytes[3]; }
  [[nodiscard]] protocol::FrameView view() const { return protocol::FrameView(bytes); }
};

struct RejectedSpan {
  ProbeClock::time_point at;
  protocol::RejectCause cause;
  std::vector<std::uint8_t> bytes;
};

class LinkProbe {
 public:
  // Every byte written and every event read, as wmaze-proto decode prints them plus "t" and "dir" (--trace).
  using Trace = std::function<void(const Json&)>;

  explicit LinkProbe(asio::io_context& io);
  LinkProbe(const LinkProbe&) = delete;
  LinkProbe& operator=(const LinkProbe&) = delete;

  // A serial device, a pty or tcp:HOST:PORT; throws io::IoError.
  void open(const std::string& path, unsigned baud);
  void close();
  void set_trace(Trace trace) { trace_ = std::move(trace); }

  // A silence this long inside a frame ends it as truncated (ARIA's receiver allows about 100 ms).
  void set_gap(std::chrono::milliseconds gap) { gap_ = gap; }

  bool send(std::span<const std::uint8_t> bytes);
  bool send_command(std::uint8_t number);
  bool send_int(std::uint8_t number, std::int32_t value);
  bool send_frame(std::uint8_t id, std::span<const std::uint8_t> payload);

  // When on, a PULSE goes out whenever nothing was written for `every` (the client's part of the watchdog).
  void set_keepalive(bool on, std::chrono::milliseconds every = std::chrono::milliseconds(400)) {
    keepalive_ = on;
    keepalive_every_ = every;
  }
  [[nodiscard]] bool keepalive() const { return keepalive_; }

  // Reads until pred() holds or the timeout passes; whether pred() held.
  bool wait(const std::function<bool()>& pred, ProbeClock::duration timeout);
  void pause(ProbeClock::duration d) { wait([] { return false; }, d); }

  [[nodiscard]] const std::vector<ReceivedFrame>& frames() const { return frames_; }
  [[nodiscard]] const std::vector<RejectedSpan>& rejected() const { return rejected_; }
  [[nodiscard]] ProbeClock::time_point last_sent() const { return last_sent_; }
  [[nodiscard]] bool lost() const { return lost_; }
  [[nodiscard]] const std::string& path() const { return port_.path(); }
  [[nodiscard]] const protocol::DecoderCounters& counters() const { return decoder_.counters(); }

 private:
  void on_bytes(std::span<const std::uint8_t> bytes);
  void on_event(const protocol::DecoderEvent& e);
  void trace_bytes(std::span<const std::uint8_t> bytes, bool from_host);

  asio::io_context& io_;
  io::SerialPort port_;
  protocol::FrameDecoder decoder_;
  std::vector<std::uint8_t> unreported_;  // bytes read but not yet in a frame or a span
  std::vector<ReceivedFrame> frames_;
  std::vector<RejectedSpan> rejected_;
  ProbeClock::time_point last_byte_{};
  ProbeClock::time_point last_sent_{};
  ProbeClock::time_point start_ = ProbeClock::now();
  std::chrono::milliseconds gap_{100};
  bool keepalive_ = false;
  std::chrono::milliseconds keepalive_every_{400};
  bool lost_ = false;
  Trace trace_;
  std::unique_ptr<CaptureDecoder> trace_in_, trace_out_;
};

}  // namespace wmaze::proto
