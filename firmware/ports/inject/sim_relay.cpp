// inject::SimRelay: SIM_* commands out to the simulator, the true pose in, SIMSTAT packets to the client.
#include "firmware/ports/inject/sim_relay.hpp"

#include <array>

#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/server_packets.hpp"
#include "wmaze/protocol/wire.hpp"

namespace wmaze::firmware::inject {

namespace {
// Small buffers: these run deep in the server's call chain, on a 2 KB stack. SIM_* commands are short (SIM_SET_POSE
// has 13 bytes of arguments); a longer one (a SIM_MESSAGE string) is not forwarded.
constexpr std::size_t kFrameBytes = 48;
}  // namespace

void SimRelay::do_command(const link::Command& command, link::Link&) {
  forward(command);
  fresh_ = false;
  if (command.id == protocol::command::kSimStat) {
    const std::int32_t mode = command.int_arg(1);
    simstat_mode_ = static_cast<std::uint8_t>(mode >= 2 ? 2 : (mode == 1 ? 1 : 0));
  }
}

void SimRelay::forward(const link::Command& command) const {
  std::array<std::uint8_t, kFrameBytes> out;
  protocol::PacketWriter w(out, id::kSim);
  w.u8(command.id);
  for (const std::uint8_t b : command.payload) w.u8(b);
  const std::size_t n = w.finish();
  if (n > 0) uart_->write({out.data(), n});
}

void SimRelay::do_after_sip(link::Link& link) {
  if (simstat_mode_ == 0 || !fresh_) return;
  send_simstat(link);
  if (simstat_mode_ == 1) simstat_mode_ = 0;
}

void SimRelay::do_frame(std::uint8_t frame_id, std::span<const std::uint8_t> payload) {
  if (frame_id != id::kTruePose) return;
  protocol::PayloadReader r(payload);
  const std::int32_t x = r.s32();
  const std::int32_t y = r.s32();
  const std::int32_t th = r.s32();
  const std::uint16_t sim_ms = r.u16();
  const std::uint16_t real_ms = r.u16();
  if (!r.ok()) return;
  x_mm_ = x;
  y_mm_ = y;
  heading_deg_ = th;
  sim_interval_ms_ = sim_ms;
  real_interval_ms_ = real_ms;
  fresh_ = true;
}

void SimRelay::send_simstat(link::Link& link) const {
  protocol::SimStat s;
  s.sim_interval = sim_interval_ms_;
  s.real_interval = real_interval_ms_;
  s.last_interval = real_interval_ms_;
  s.true_x = x_mm_;
  s.true_y = y_mm_;
  s.true_th = heading_deg_;
  s.fields_present = protocol::kSimStatRequiredFields;
  std::array<std::uint8_t, kFrameBytes> out{};
  const std::size_t n = protocol::encode_simstat(s, out);
  if (n > 0) link.send({out.data(), n});
}

}  // namespace wmaze::firmware::inject
