// Test rigs: a core on the host port's plain devices, a stepped clock, a wheel/encoder plant and a frame recorder.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>

#include "firmware/core/arcos/server.hpp"
#include "firmware/core/ir/board.hpp"
#include "firmware/ports/host/memory_uart.hpp"
#include "firmware/ports/host/plain_devices.hpp"
#include "wmaze/protocol/args.hpp"
#include "wmaze/protocol/frame_decoder.hpp"
#include "wmaze/protocol/wire.hpp"

// Small targets (the STM32F100's 8 KB) build the rigs smaller; the cases fit either size.
#ifndef WMAZE_TEST_UART_BYTES
#define WMAZE_TEST_UART_BYTES 1024
#endif
#ifndef WMAZE_TEST_RECORDED_FRAMES
#define WMAZE_TEST_RECORDED_FRAMES 24
#endif

namespace wmaze::firmware::testing {

using TestUart = host::MemoryUart<WMAZE_TEST_UART_BYTES>;

// One frame the device sent, with the board time of the tick that produced it.
struct Recorded {
  std::uint32_t at_ms = 0;
  std::uint8_t id = 0;
  std::uint8_t size = 0;  // payload bytes
  std::array<std::uint8_t, 140> payload{};
  std::span<const std::uint8_t> data() const { return {payload.data(), size}; }
};

// Keeps the last Capacity frames and a count per ID.
class Recorder {
 public:
  static constexpr std::size_t kCapacity = WMAZE_TEST_RECORDED_FRAMES;
  void add(std::uint32_t at_ms, const protocol::FrameView& frame) {
    Recorded& r = frames_[total_ % kCapacity];
    r.at_ms = at_ms;
    r.id = frame.id();
    const auto payload = frame.payload();
    r.size = static_cast<std::uint8_t>(payload.size() < r.payload.size() ? payload.size() : r.payload.size());
    std::memcpy(r.payload.data(), payload.data(), r.size);
    ++total_;
    ++per_id_[frame.id()];
    last_bytes_ = frame.bytes().size();
  }
  void clear() {
    total_ = 0;
    per_id_.fill(0);
  }
  std::uint32_t total() const { return total_; }
  std::uint16_t count(std::uint8_t id) const { return per_id_[id]; }
  // The i-th most recent frame of any ID (0 = newest); nullptr when not kept.
  const Recorded* recent(std::uint32_t i) const {
    if (i >= total_ || i >= kCapacity) return nullptr;
    return &frames_[(total_ - 1 - i) % kCapacity];
  }
  const Recorded* last(std::uint8_t id) const {
    for (std::uint32_t i = 0; i < total_ && i < kCapacity; ++i) {
      const Recorded* r = recent(i);
      if (r->id == id) return r;
    }
    return nullptr;
  }
  std::size_t last_frame_bytes() const { return last_bytes_; }

 private:
  std::array<Recorded, kCapacity> frames_{};
  std::uint32_t total_ = 0;
  std::array<std::uint16_t, 256> per_id_{};
  std::size_t last_bytes_ = 0;
};

// The client end of a MemoryUart: writes commands, decodes and records what comes back.
class Client {
 public:
  explicit Client(TestUart& uart) : uart_(&uart) {}

  void raw(std::span<const std::uint8_t> bytes) { uart_->client_write(bytes); }
  void raw(const char* text) { raw({reinterpret_cast<const std::uint8_t*>(text), std::strlen(text)}); }
  void send(std::uint8_t id) { frame(id, [](protocol::PacketWriter&) {}); }
  void send_int(std::uint8_t id, std::int32_t value) {
    frame(id, [value](protocol::PacketWriter& w) { protocol::write_int_arg(w, value); });
  }
  void send_str(std::uint8_t id, std::span<const std::uint8_t> text) {
    frame(id, [text](protocol::PacketWriter& w) {
      w.u8(protocol::kArgString);
      w.u8(static_cast<std::uint8_t>(text.size()));
      w.bytes(text);
    });
  }
  void send_payload(std::uint8_t id, std::span<const std::uint8_t> payload) {
    frame(id, [payload](protocol::PacketWriter& w) { w.bytes(payload); });
  }
  template <typename Fill>
  void frame(std::uint8_t id, Fill&& fill) {
    std::array<std::uint8_t, protocol::kMaxSendFrameBytes> out;
    protocol::PacketWriter w(out, id);
    fill(w);
    raw({out.data(), w.finish()});
  }
  // Decodes everything the device sent so far.
  void drain(std::uint32_t now_ms) {
    std::array<std::uint8_t, 64> chunk;
    for (std::size_t n; (n = uart_->client_read(chunk)) > 0;) {
      for (std::size_t i = 0; i < n; ++i) {
        decoder_.feed(chunk[i], [&](const protocol::DecoderEvent& e) {
          if (e.kind == protocol::DecoderEvent::Kind::kFrame) rec.add(now_ms, e.frame());
        });
      }
    }
  }
  const protocol::DecoderCounters& decoder_counters() const { return decoder_.counters(); }

  Recorder rec;

 private:
  TestUart* uart_;
  protocol::FrameDecoder decoder_;
};

// The ARCOS server on plain devices, with a plant that turns the commanded wheel speeds into encoder ticks.
struct ArcosRig {
  TestUart uart;
  host::PlainDrive drive;
  host::PlainEncoders encoders;
  host::PlainSonar sonar{16};
  arcos::Server server{{uart, drive, encoders, sonar}};
  Client client{uart};
  std::uint32_t now_ms = 0;
  std::uint32_t tick_ms = 10;
  bool plant = true;
  bool pulse = true;  // like ARIA, a PULSE at least every 500 ms while open (the watchdog test turns it off)
  std::uint32_t last_pulse_ms = 0;
  double left_ticks = 0.0;
  double right_ticks = 0.0;

  void step() {
    now_ms += tick_ms;
    if (plant && drive.enabled()) {
      const double per_ms = static_cast<double>(server.params().ticks_per_mm) * 0.001 * tick_ms;
      left_ticks += drive.commanded().left_mm_s * per_ms;
      right_ticks += drive.commanded().right_mm_s * per_ms;
      encoders.set({static_cast<std::int32_t>(std::lround(left_ticks)), static_cast<std::int32_t>(std::lround(right_ticks))});
    }
    if (pulse && server.link().is_open() && now_ms - last_pulse_ms >= 500) {
      client.send(0);
      last_pulse_ms = now_ms;
    }
    server.tick(now_ms);
    client.drain(now_ms);
  }
  void run(std::uint32_t ms) {
    for (std::uint32_t t = 0; t < ms; t += tick_ms) step();
  }
  // The ARIA handshake (docs/arcos.md §2.2), then OPEN 1; returns true when the device answered every step.
  bool connect_like_aria() {
    server.tick(now_ms);
    client.raw("WMS2\r");
    for (std::uint8_t id = 0; id < 3; ++id) {
      client.send(id);
      run(20);
      const Recorded* r = client.rec.recent(0);
      if (r == nullptr || r->id != id) return false;
    }
    client.send_int(1, 1);
    run(10);
    return server.link().is_open();
  }
  bool open_and_enable() {
    if (!connect_like_aria()) return false;
    client.send_int(4, 1);
    run(10);
    client.rec.clear();
    return server.motors_enabled();
  }
  float heading_deg() const { return server.odometry().heading_deg(); }
};

// The IR board on plain analog inputs.
struct IrRig {
  TestUart uart;
  host::PlainAnalogIn sensors;
  ir::Board board{uart, sensors};
  Client client{uart};
  std::uint32_t now_ms = 0;
  std::uint32_t tick_ms = 1;

  void step() {
    now_ms += tick_ms;
    board.tick(now_ms);
    client.drain(now_ms);
  }
  void run(std::uint32_t ms) {
    for (std::uint32_t t = 0; t < ms; t += tick_ms) step();
  }
  bool connect() {
    board.tick(now_ms);
    for (std::uint8_t id = 0; id < 3; ++id) {
      client.send(id);
      run(5);
      const Recorded* r = client.rec.recent(0);
      if (r == nullptr || r->id != id) return false;
    }
    client.send(1);
    run(1);
    client.rec.clear();
    return board.link().is_open();
  }
};

inline std::uint16_t le16(std::span<const std::uint8_t> d, std::size_t at) {
  return static_cast<std::uint16_t>(d[at] | d[at + 1] << 8);
}
inline std::int16_t sle16(std::span<const std::uint8_t> d, std::size_t at) { return static_cast<std::int16_t>(le16(d, at)); }
inline std::uint32_t le32(std::span<const std::uint8_t> d, std::size_t at) {
  return static_cast<std::uint32_t>(d[at] | d[at + 1] << 8 | d[at + 2] << 16) | static_cast<std::uint32_t>(d[at + 3]) << 24;
}

}  // namespace wmaze::firmware::testing
