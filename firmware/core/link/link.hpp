// link::Link: the session layer both images share (docs/arcos.md §2): wait state, SYNC0/1/2, OPEN/CLOSE/PULSE.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "firmware/core/link/command.hpp"
#include "firmware/hal/uart.hpp"
#include "wmaze/protocol/frame_decoder.hpp"

namespace wmaze::firmware::link {

inline constexpr std::uint8_t kSync0 = 0;  // PULSE once open
inline constexpr std::uint8_t kSync1 = 1;  // OPEN once synchronised
inline constexpr std::uint8_t kSync2 = 2;  // CLOSE once synchronised (or with an argument, in any state)
// A silence this long (board ms) inside a frame abandons it: ARIA's receiver gives up after about 100 ms.
inline constexpr std::uint16_t kDefaultInterByteTimeoutMs = 100;

// The three NUL-terminated strings of the SYNC2 reply; each at most 19 characters (p2os copies into char[20]).
struct Identity {
  const char* name;
  const char* robot_class;
  const char* subclass;
};

enum class State : std::uint8_t {
  kWaitSync0,  // power-up, after CLOSE: only SYNC0 does anything
  kWaitSync1,  // SYNC0 echoed
  kWaitSync2,  // SYNC1 echoed
  kSynced,     // SYNC2 answered with the identity, waiting for OPEN
  kOpen,       // servers running: IDs 0/1/2 are PULSE/OPEN/CLOSE, everything else goes to the core
};

struct LinkCounters {
  std::uint32_t commands = 0;         // commands handed to the core
  std::uint32_t out_of_sequence = 0;  // sync packets that restarted the handshake
  std::uint32_t tx_overflows = 0;     // frames the UART could not take whole
};

// The core's side of the session, as a template parameter (no virtual calls):
//   void on_open(std::uint32_t now_ms); void on_close(std::uint32_t now_ms);
//   void on_command(const Command&, std::uint32_t now_ms);
class Link {
 public:
  Link(hal::Uart& uart, const Identity& identity) : uart_(&uart), identity_(&identity) {}

  // Reads what the UART has, runs the handshake, and hands every command received while open to `core`.
  // A frame still incomplete after the inter-byte timeout is abandoned (counted as timed_out) and the bytes
  // after its FA are decoded again, so one corrupted count byte delays the commands behind it by at most that.
  template <typename Core>
  void poll(std::uint32_t now_ms, Core& core) {
    auto on_event = [&](const protocol::DecoderEvent& event) {
      if (event.kind == protocol::DecoderEvent::Kind::kFrame) handle(event.frame(), now_ms, core);
    };
    std::array<std::uint8_t, 16> chunk;
    for (;;) {
      const std::size_t n = uart_->read(chunk);
      // Checked before new bytes too: after a silence they begin afresh rather than complete the old frame (once
      // bytes came this tick, last_byte_ms_ is now_ms and this no longer holds).
      if (inter_byte_timeout_ms_ != 0 && !decoder_.idle() && now_ms - last_byte_ms_ >= inter_byte_timeout_ms_) {
        decoder_.time_out(on_event);
      }
      if (n == 0) return;
      last_byte_ms_ = now_ms;
      for (std::size_t i = 0; i < n; ++i) decoder_.feed(chunk[i], on_event);
    }
  }

  // The silence inside a frame after which it is abandoned, in board ms (0: never; ARIA gives up after ~100).
  void set_inter_byte_timeout_ms(std::uint16_t ms) { inter_byte_timeout_ms_ = ms; }
  std::uint16_t inter_byte_timeout_ms() const { return inter_byte_timeout_ms_; }

  // Sends one frame built with protocol::PacketWriter; false (and counted) if the UART could not take it whole.
  bool send(std::span<const std::uint8_t> frame);

  State state() const { return state_; }
  bool is_open() const { return state_ == State::kOpen; }
  // Board time of the last good packet from the client (the watchdog's reference).
  std::uint32_t last_packet_ms() const { return last_packet_ms_; }
  const LinkCounters& counters() const { return counters_; }
  const protocol::DecoderCounters& decoder_counters() const { return decoder_.counters(); }

 private:
  enum class Action : std::uint8_t { kNone, kOpened, kClosed, kCommand };
  // The handshake state machine: what a frame does to the session.
  Action on_frame(const protocol::FrameView& frame);
  void echo(std::uint8_t id);
  void send_identity();

  template <typename Core>
  void handle(const protocol::FrameView& frame, std::uint32_t now_ms, Core& core) {
    last_packet_ms_ = now_ms;
    switch (on_frame(frame)) {
      case Action::kOpened: core.on_open(now_ms); break;
      case Action::kClosed: core.on_close(now_ms); break;
      case Action::kCommand:
        ++counters_.commands;
        core.on_command(Command{frame.id(), frame.payload()}, now_ms);
        break;
      case Action::kNone: break;
    }
  }

  hal::Uart* uart_;
  const Identity* identity_;
  protocol::FrameDecoder decoder_;
  State state_ = State::kWaitSync0;
  std::uint32_t last_packet_ms_ = 0;
  std::uint32_t last_byte_ms_ = 0;
  std::uint16_t inter_byte_timeout_ms_ = kDefaultInterByteTimeoutMs;
  LinkCounters counters_;
};

}  // namespace wmaze::firmware::link
