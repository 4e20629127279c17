// proto::LinkProbe: io::SerialPort (serial, pty or TCP) under the shared frame decoder, with every event kept.
#include "link_probe.hpp"

#include <algorithm>
#include <array>

#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/frame.hpp"

namespace wmaze::proto {

LinkProbe::LinkProbe(asio::io_context& io) : io_(io), port_(io) {}

void LinkProbe::open(const std::string& path, unsigned baud) {
  port_.open(path, baud);
  decoder_ = protocol::FrameDecoder{};
  unreported_.clear();
  lost_ = false;
  last_sent_ = ProbeClock::now();
  port_.start_reading([this](std::span<const std::uint8_t> bytes) { on_bytes(bytes); },
                      [this](const std::error_code&) { lost_ = true; });
}

void LinkProbe::close() { port_.close(); }

void LinkProbe::trace_bytes(std::span<const std::uint8_t> bytes, bool from_host) {
  if (!trace_) return;
  auto& decoder = from_host ? trace_out_ : trace_in_;
  if (!decoder) {
    const char* dir = from_host ? "host->device" : "device->host";
    decoder = std::make_unique<CaptureDecoder>(from_host ? Direction::kHost : Direction::kRobot,
                                               [this, dir](const Json& event) {
                                                 Json j;
                                                 j["t"] = std::chrono::duration<double>(ProbeClock::now() - start_).count();
                                                 j["dir"] = dir;
                                                 j.update(event);
                                                 trace_(j);
                                               });
  }
  decoder->feed(bytes);
  if (from_host) decoder->finish();  // what we write is whole (or cut on purpose): report it now
}

void LinkProbe::on_bytes(std::span<const std::uint8_t> bytes) {
  last_byte_ = ProbeClock::now();
  trace_bytes(bytes, false);
  for (std::uint8_t b : bytes) {
    unreported_.push_back(b);
    decoder_.feed(b, [this](const protocol::DecoderEvent& e) { on_event(e); });
  }
}

void LinkProbe::on_event(const protocol::DecoderEvent& e) {
  const std::size_t n = std::min(e.bytes, unreported_.size());
  std::vector<std::uint8_t> bytes(unreported_.begin(), unreported_.begin() + static_cast<std::ptrdiff_t>(n));
  unreported_.erase(unreported_.begin(), unreported_.begin() + static_cast<std::ptrdiff_t>(n));
  if (e.kind == protocol::DecoderEvent::Kind::kFrame) {
    frames_.push_back({last_byte_, std::move(bytes)});
  } else {
    rejected_.push_back({last_byte_, e.cause, std::move(bytes)});
  }
}

bool LinkProbe::send(std::span<const std::uint8_t> bytes) {
  last_sent_ = ProbeClock::now();
  trace_bytes(bytes, true);
  if (!port_.write(bytes)) {
    lost_ = true;
    return false;
  }
  return true;
}

bool LinkProbe::send_command(std::uint8_t number) {
  std::array<std::uint8_t, protocol::kMaxFrameBytes> buf{};
  return send(std::span(buf.data(), protocol::encode_command(number, buf)));
}

bool LinkProbe::send_int(std::uint8_t number, std::int32_t value) {
  std::array<std::uint8_t, protocol::kMaxFrameBytes> buf{};
  return send(std::span(buf.data(), protocol::encode_int_command(number, value, buf)));
}

bool LinkProbe::send_frame(std::uint8_t id, std::span<const std::uint8_t> payload) {
  std::array<std::uint8_t, protocol::kMaxFrameBytes> buf{};
  return send(std::span(buf.data(), protocol::encode_frame(id, payload, buf)));
}

bool LinkProbe::wait(const std::function<bool()>& pred, ProbeClock::duration timeout) {
  const auto deadline = ProbeClock::now() + timeout;
  constexpr auto kSlice = std::chrono::milliseconds(10);
  for (;;) {
    if (pred()) return true;
    const auto now = ProbeClock::now();
    if (now >= deadline || lost_) return false;
    if (keepalive_ && now - last_sent_ >= keepalive_every_) send_command(protocol::command::kPulse);
    if (!decoder_.idle() && gap_.count() > 0 && now - last_byte_ >= gap_) {
      decoder_.finish([this](const protocol::DecoderEvent& e) { on_event(e); });
      continue;
    }
    if (io_.stopped()) io_.restart();
    io_.run_one_for(std::min<ProbeClock::duration>(deadline - now, kSlice));
  }
}

}  // namespace wmaze::proto
