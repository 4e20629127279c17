// inject::InjectionLink: decoding the injected sensor frames and encoding the actuator frames.
#include "firmware/ports/inject/injection_link.hpp"

#include "wmaze/protocol/wire.hpp"

namespace wmaze::firmware::inject {

void InjectionLink::poll(std::uint32_t now_ms) {
  std::array<std::uint8_t, 16> chunk;
  for (;;) {
    const std::size_t n = uart_->read(chunk);
    if (n == 0) break;
    for (std::size_t i = 0; i < n; ++i) {
      decoder_.feed(chunk[i], [this](const protocol::DecoderEvent& event) {
        if (event.kind == protocol::DecoderEvent::Kind::kFrame) handle(event.frame().id(), event.frame().payload());
      });
    }
  }
  if (wheels_dirty_ || static_cast<std::int32_t>(now_ms - next_wheels_ms_) >= 0) {
    send_wheels(now_ms);
    wheels_dirty_ = false;
    next_wheels_ms_ = now_ms + kWheelsRefreshMs;
  }
}

void InjectionLink::handle(std::uint8_t frame_id, std::span<const std::uint8_t> payload) {
  protocol::PayloadReader r(payload);
  switch (frame_id) {
    case id::kEncoders: {
      const std::int32_t left = r.s32();
      const std::int32_t right = r.s32();
      if (r.ok()) counts_ = {left, right};
      break;
    }
    case id::kSonar: {
      std::size_t disc = r.u8();
      while (r.remaining() >= 2 && disc < kDiscs) {
        const std::size_t a = disc / 8;
        if (pinging_[a] && disc == fired_[a]) echoed_[a] = true;  // the answer to that array's disc in flight
        ranges_[disc++] = r.u16();
      }
      break;
    }
    case id::kIr:
      for (std::size_t i = 0; i < kIrChannels && r.remaining() > 0; ++i) ir_[i] = r.u8();
      break;
    case id::kStatus: {
      const std::uint8_t stalls = r.u8();
      const std::uint8_t front = r.u8();
      const std::uint8_t rear = r.u8();
      const std::uint8_t battery = r.u8();
      if (r.ok()) status_ = {(stalls & 1u) != 0, (stalls & 2u) != 0, front, rear, battery};
      break;
    }
    default:  // not ours: the listener's, if any
      if (listener_ != nullptr) listener_->frame(frame_id, payload);
      break;
  }
}

void InjectionLink::send_wheels(std::uint32_t now_ms) {
  std::array<std::uint8_t, 20> out;
  protocol::PacketWriter w(out, id::kWheels);
  w.u8(enabled_ ? 1 : 0);
  w.s16(wheels_.left_mm_s);
  w.s16(wheels_.right_mm_s);
  w.u32(now_ms);
  const std::size_t n = w.finish();
  uart_->write({out.data(), n});
}

void InjectionLink::do_enable(bool on) {
  if (on != enabled_) wheels_dirty_ = true;
  enabled_ = on;
}

void InjectionLink::do_command(hal::WheelSpeeds speeds) {
  if (!(speeds == wheels_)) wheels_dirty_ = true;
  wheels_ = speeds;
}

void InjectionLink::do_fire(std::uint8_t disc) {
  if (disc >= kDiscs) return;
  const std::size_t a = disc / 8;
  older_ = static_cast<std::uint8_t>(pinging_[1 - a] ? 1 - a : a);
  fired_[a] = disc;
  pinging_[a] = true;
  echoed_[a] = false;
  std::array<std::uint8_t, 8> out;
  protocol::PacketWriter w(out, id::kPing);
  w.u8(disc);
  const std::size_t n = w.finish();
  uart_->write({out.data(), n});
}

bool InjectionLink::do_collect(hal::SonarEcho& out) {
  // The echo is the first SONAR frame with this disc after the ping (a simulator answers the PING), as a real
  // transducer's echo comes some milliseconds after the burst; without one the reading is lost at the next fire.
  for (const std::size_t a : {std::size_t{older_}, std::size_t{1u - older_}}) {
    if (!pinging_[a] || !echoed_[a]) continue;
    pinging_[a] = false;
    older_ = static_cast<std::uint8_t>(1 - a);
    out = {fired_[a], ranges_[fired_[a]]};
    return true;
  }
  return false;
}

}  // namespace wmaze::firmware::inject
