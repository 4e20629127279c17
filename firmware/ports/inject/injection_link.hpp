// inject::InjectionLink: sensors in and actuators out over a second UART (processor-in-the-loop under QEMU).
//
// The frames use the ARCOS framing (protocol/) with private IDs 0xA0-0xAF, which neither ARCOS nor the IR
// board use. Simulator -> board:
//   0xA0 ENCODERS  s32 left, s32 right     accumulated encoder ticks
//   0xA1 SONAR     u8 first disc, n x u16  ranges in mm of discs first, first+1, ...; the fired disc's echo is
//                                          collected once a SONAR frame with it arrives after its PING
//   0xA2 IR        4 x u8                  analog levels of the IR channels
//   0xA3 STATUS    u8 stall bits (bit0 left, bit1 right), u8 front bumpers, u8 rear bumpers, u8 battery dV
// Board -> simulator:
//   0xA8 WHEELS    u8 enabled, s16 left mm/s, s16 right mm/s, u32 board time ms   on every change and every 20 ms
//                  (the board's clock, so a simulator can integrate the wheels in the board's time)
//   0xA9 PING      u8 disc                                      when a sonar disc is fired
// Frames with other IDs go to an optional FrameListener (the ARCOS image's SimRelay: 0xA4 TRUEPOSE in, 0xAA SIM
// out, see sim_relay.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "firmware/hal/analog_in.hpp"
#include "firmware/hal/drive.hpp"
#include "firmware/hal/encoders.hpp"
#include "firmware/hal/sonar.hpp"
#include "firmware/hal/uart.hpp"
#include "wmaze/protocol/frame_decoder.hpp"

namespace wmaze::firmware::inject {

namespace id {
inline constexpr std::uint8_t kEncoders = 0xA0;
inline constexpr std::uint8_t kSonar = 0xA1;
inline constexpr std::uint8_t kIr = 0xA2;
inline constexpr std::uint8_t kStatus = 0xA3;
inline constexpr std::uint8_t kWheels = 0xA8;
inline constexpr std::uint8_t kPing = 0xA9;
inline constexpr std::uint8_t kTruePose = 0xA4;  // sim -> board (SimRelay)
inline constexpr std::uint8_t kSim = 0xAA;       // board -> sim (SimRelay)
}  // namespace id

// Receives the link's frames that InjectionLink does not handle itself.
class FrameListener {
 public:
  void frame(std::uint8_t frame_id, std::span<const std::uint8_t> payload) { do_frame(frame_id, payload); }

 protected:
  FrameListener() = default;
  FrameListener(const FrameListener&) = default;
  FrameListener& operator=(const FrameListener&) = default;
  ~FrameListener() = default;

 private:
  virtual void do_frame(std::uint8_t frame_id, std::span<const std::uint8_t> payload) = 0;
};

class InjectionLink final : public hal::Drive, public hal::Encoders, public hal::Sonar, public hal::AnalogIn {
 public:
  static constexpr std::uint8_t kDiscs = 16;
  static constexpr std::uint8_t kIrChannels = 4;
  static constexpr std::uint32_t kWheelsRefreshMs = 20;

  explicit InjectionLink(hal::Uart& uart) : uart_(&uart) {}

  // Reads the injected values that arrived; re-sends the wheel command when it is due.
  void poll(std::uint32_t now_ms);
  std::uint32_t frames_received() const { return decoder_.counters().frames; }
  // Frames with IDs not listed above go here (nullptr: ignored).
  void set_listener(FrameListener* listener) { listener_ = listener; }

 private:
  void handle(std::uint8_t frame_id, std::span<const std::uint8_t> payload);
  void send_wheels(std::uint32_t now_ms);

  // hal::Drive
  void do_enable(bool on) override;
  void do_command(hal::WheelSpeeds speeds) override;
  hal::DriveStatus do_status() const override { return status_; }
  // hal::Encoders
  hal::EncoderCounts do_counts() const override { return counts_; }
  // hal::Sonar
  std::uint8_t do_discs() const override { return kDiscs; }
  void do_fire(std::uint8_t disc) override;
  bool do_collect(hal::SonarEcho& out) override;
  // hal::AnalogIn
  std::uint8_t do_channels() const override { return kIrChannels; }
  std::uint8_t do_read(std::uint8_t channel) override { return channel < kIrChannels ? ir_[channel] : 0; }

  hal::Uart* uart_;
  FrameListener* listener_ = nullptr;
  protocol::FrameDecoder decoder_;
  hal::DriveStatus status_{};
  hal::EncoderCounts counts_{};
  std::array<std::uint16_t, kDiscs> ranges_{};
  std::array<std::uint8_t, kIrChannels> ir_{};
  // One ping in flight per array (front: discs 0-7, rear: 8-15), as the scheduler fires them half a cycle
  // apart and the simulator's answer may come later than that under QEMU.
  static constexpr std::size_t kArrays = 2;
  std::array<std::uint8_t, kArrays> fired_{};
  std::array<bool, kArrays> pinging_{};
  std::array<bool, kArrays> echoed_{};
  std::uint8_t older_ = 0;  // the array whose ping went out first (its echo is collected first)
  bool enabled_ = false;
  hal::WheelSpeeds wheels_{};
  bool wheels_dirty_ = true;
  std::uint32_t next_wheels_ms_ = 0;
};

}  // namespace wmaze::firmware::inject
