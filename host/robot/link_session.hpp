// robot::LinkSession: the client side of the session layer both devices share (docs/arcos.md §2): a serial port,
// the frame decoder, the SYNC0/1/2 handshake with ARIA's retries, and dispatch of every later frame.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <asio/executor_work_guard.hpp>
#include <asio/io_context.hpp>
#include <asio/steady_timer.hpp>

#include "io/serial_port.hpp"
#include "wmaze/protocol/frame.hpp"
#include "wmaze/protocol/frame_decoder.hpp"

namespace wmaze::robot {

// The device did not answer as a device of its kind should; the message says which step failed.
class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The SYNC2 answer: robot name, class, subclass.
struct DeviceIdentity {
  std::string name;
  std::string robot_class;
  std::string subclass;
};

struct SessionOptions {
  unsigned baud = 9600;
  // How long to wait for each echo of the handshake (ARIA: 1000 ms).
  std::chrono::milliseconds sync_timeout{1000};
  // Handshake attempts that got no answer before giving up (ARIA gives up after >10 silent tries).
  int silent_tries = 6;
  // All attempts, answered or not (ARIA: 50).
  int max_attempts = 30;
  // Write ARIA's radio-modem string "WMS2\r" before the first SYNC0.
  bool radio_preamble = false;
};

// Counters a person reads to judge a link. The *_retries count commands sent again because the device's reports
// did not show their effect (a lost or corrupted command), each a fault the link recovered from.
struct LinkStats {
  std::uint64_t frames = 0;
  std::uint64_t rejected_bytes = 0;  // garbage, bad header/count/checksum
  std::uint64_t bad_checksums = 0;
  std::uint64_t handshake_attempts = 0;
  std::uint64_t reconnects = 0;
  std::uint64_t open_retries = 0;    // OPEN again: no SIP (IRSTATUS) stream after it
  std::uint64_t config_retries = 0;  // CONFIG again: no CONFIG (IRCONFIG) reply, or settings not in it
  std::uint64_t enable_retries = 0;  // ENABLE again: the SIP's motors-enabled bit stayed clear
  std::uint64_t sonar_retries = 0;   // SONAR again: no readings arrived
  std::uint64_t pose_retries = 0;    // SIM_SET_POSE again: SIMSTAT's true pose not at the start
  std::uint64_t stop_retries = 0;    // the stop again: the SIPs still showed motion
  std::uint64_t motion_retries = 0;  // an action's VEL/RVEL again: the SIPs' speeds were not the commanded ones
  std::uint64_t limit_retries = 0;   // SETV/SETRV/SETA/SETRA again: the CONFIG showed other working limits
  std::uint64_t flushes = 0;         // fillers sent before a retry (see LinkSession::flush_device)
};

class LinkSession {
 public:
  using OnFrame = std::function<void(const protocol::FrameView&)>;

  LinkSession(asio::io_context& io, std::string device_kind);

  // Opens the port and starts reading (frames go to the handshake until it succeeds, then to on_frame).
  void open(const std::string& path, unsigned baud);
  void close();
  // SYNC0/1/2 with retries as ARIA does them; throws LinkError.
  DeviceIdentity handshake(const SessionOptions& options);
  // Opens `path` again and runs `open_session` (the client's handshake and set-up) until it succeeds or `window`
  // of wall time has passed, each attempt counted in stats().reconnects; false when the window passed.
  bool reconnect(const std::string& path, unsigned baud, std::chrono::steady_clock::duration window,
                 const std::function<void()>& open_session);

  void set_on_frame(OnFrame on_frame) { on_frame_ = std::move(on_frame); }
  // A silence this long (wall time) inside a frame abandons it, counted as timed_out (0: never), as ARIA's
  // receiver does after about 100 ms; the frames that came meanwhile are decoded again.
  void set_inter_byte_timeout(std::chrono::milliseconds timeout) { inter_byte_timeout_ = timeout; }
  [[nodiscard]] const protocol::DecoderCounters& decoder_counters() const { return decoder_.counters(); }
  bool send(std::span<const std::uint8_t> frame);
  bool send_command(std::uint8_t number);
  bool send_int(std::uint8_t number, std::int32_t value);
  // Writes a frame's worth of zero bytes. A corrupted count byte leaves the device's decoder collecting up to a
  // whole frame, swallowing the commands sent meanwhile; the filler completes that frame (the decoder then
  // rescans what it swallowed) so a command sent again lands. Sent before the second retry and later ones (at
  // 9600 baud it holds the line for 0.2 s, so not before the first).
  bool flush_device();

  // Runs all links' handlers until pred() or the wall timeout.
  template <typename Pred>
  bool run_until(Pred&& pred, std::chrono::steady_clock::duration timeout);

  [[nodiscard]] bool lost() const { return lost_; }
  [[nodiscard]] bool is_open() const { return port_.is_open(); }
  [[nodiscard]] const std::string& path() const { return port_.path(); }
  // Bytes read from and written to the device since construction, over every open (wmaze-sim's lockstep counts).
  [[nodiscard]] std::uint64_t bytes_read() const { return bytes_read_; }
  [[nodiscard]] std::uint64_t bytes_written() const { return bytes_written_; }
  [[nodiscard]] const LinkStats& stats() const { return stats_; }
  [[nodiscard]] LinkStats& stats() { return stats_; }
  [[nodiscard]] asio::io_context& io() { return io_; }
  [[nodiscard]] const std::string& kind() const { return kind_; }

 private:
  void on_bytes(std::span<const std::uint8_t> bytes);
  void on_event(const protocol::DecoderEvent& e);
  // Arms the inter-byte timer while a frame is in progress.
  void watch_gap();
  bool wait_frame(std::chrono::milliseconds timeout, std::vector<std::uint8_t>& frame);

  asio::io_context& io_;
  asio::executor_work_guard<asio::io_context::executor_type> work_;
  std::string kind_;
  io::SerialPort port_;
  protocol::FrameDecoder decoder_;
  std::chrono::milliseconds inter_byte_timeout_{100};
  std::chrono::steady_clock::time_point last_bytes_at_{};
  asio::steady_timer gap_timer_;
  bool handshaking_ = false;
  std::deque<std::vector<std::uint8_t>> pending_;  // frames received during the handshake
  OnFrame on_frame_;
  bool lost_ = false;
  LinkStats stats_;
  std::uint64_t bytes_read_ = 0;
  std::uint64_t bytes_written_ = 0;
};

}  // namespace wmaze::robot

#include "io/run_until.hpp"

namespace wmaze::robot {
template <typename Pred>
bool LinkSession::run_until(Pred&& pred, std::chrono::steady_clock::duration timeout) {
  return io::run_until(io_, pred, timeout);
}
}  // namespace wmaze::robot
