// The injection link (UART1 under QEMU): injected sensor frames reach the HAL, wheel commands come back out.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "firmware/ports/host/memory_uart.hpp"
#include "firmware/core/link/link.hpp"
#include "firmware/ports/inject/injection_link.hpp"
#include "firmware/ports/inject/sim_relay.hpp"
#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/server_packets.hpp"
#include "wmaze/protocol/frame_decoder.hpp"
#include "wmaze/protocol/wire.hpp"

namespace wmaze::firmware {
namespace {

template <typename Fill>
void inject(host::MemoryUart<1024>& uart, std::uint8_t id, Fill&& fill) {
  std::array<std::uint8_t, protocol::kMaxSendFrameBytes> out;
  protocol::PacketWriter w(out, id);
  fill(w);
  uart.client_write({out.data(), w.finish()});
}

struct Sent {
  std::uint8_t id;
  std::vector<std::uint8_t> payload;
};

std::vector<Sent> drain(host::MemoryUart<1024>& uart, protocol::FrameDecoder& decoder) {
  std::vector<Sent> frames;
  std::array<std::uint8_t, 64> chunk;
  for (std::size_t n; (n = uart.client_read(chunk)) > 0;) {
    decoder.feed(std::span<const std::uint8_t>(chunk.data(), n), [&](const protocol::DecoderEvent& e) {
      if (e.kind == protocol::DecoderEvent::Kind::kFrame) {
        frames.push_back({e.frame().id(), {e.frame().payload().begin(), e.frame().payload().end()}});
      }
    });
  }
  return frames;
}

TEST(InjectionLink, injected_sensors_reach_the_hal) {
  host::MemoryUart<1024> uart;
  inject::InjectionLink dev(uart);
  inject(uart, inject::id::kEncoders, [](protocol::PacketWriter& w) { w.s32(-70000); w.s32(12345); });
  inject(uart, inject::id::kSonar, [](protocol::PacketWriter& w) { w.u8(14); w.u16(1500); w.u16(2500); });
  inject(uart, inject::id::kIr, [](protocol::PacketWriter& w) { w.u8(1); w.u8(2); w.u8(3); w.u8(250); });
  inject(uart, inject::id::kStatus, [](protocol::PacketWriter& w) { w.u8(2); w.u8(0x10); w.u8(0x01); w.u8(121); });
  dev.poll(0);
  hal::Encoders& enc = dev;
  EXPECT_EQ(enc.counts(), (hal::EncoderCounts{-70000, 12345}));
  hal::AnalogIn& ir = dev;
  EXPECT_EQ(ir.read(0), 1);
  EXPECT_EQ(ir.read(3), 250);
  hal::Drive& drive = dev;
  EXPECT_FALSE(drive.status().left_stalled);
  EXPECT_TRUE(drive.status().right_stalled);
  EXPECT_EQ(drive.status().front_bumpers, 0x10);
  EXPECT_EQ(drive.status().battery_dv, 121);
  hal::Sonar& sonar = dev;
  hal::SonarEcho echo;
  EXPECT_FALSE(sonar.collect(echo));
  sonar.fire(15);
  EXPECT_FALSE(sonar.collect(echo));  // no echo until the simulator answers the PING
  inject(uart, inject::id::kSonar, [](protocol::PacketWriter& w) { w.u8(15); w.u16(2600); });
  dev.poll(1);
  ASSERT_TRUE(sonar.collect(echo));
  EXPECT_EQ(echo.disc, 15);
  EXPECT_EQ(echo.range_mm, 2600);
  EXPECT_FALSE(sonar.collect(echo));  // one echo per ping
  EXPECT_EQ(dev.frames_received(), 5u);
}

TEST(InjectionLink, wheel_commands_and_board_time_go_out_on_change_and_every_20_ms) {
  host::MemoryUart<1024> uart;
  inject::InjectionLink dev(uart);
  protocol::FrameDecoder decoder;
  hal::Drive& drive = dev;
  dev.poll(0);
  auto frames = drain(uart, decoder);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, inject::id::kWheels);
  drive.enable(true);
  drive.command({-300, 450});
  dev.poll(10);
  frames = drain(uart, decoder);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].payload, (std::vector<std::uint8_t>{1, 0xD4, 0xFE, 0xC2, 0x01, 10, 0, 0, 0}));
  dev.poll(25);
  EXPECT_TRUE(drain(uart, decoder).empty());
  dev.poll(30);
  EXPECT_EQ(drain(uart, decoder).size(), 1u);
  hal::Sonar& sonar = dev;
  sonar.fire(3);
  frames = drain(uart, decoder);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, inject::id::kPing);
  EXPECT_EQ(frames[0].payload, (std::vector<std::uint8_t>{3}));
}

TEST(InjectionLink, foreign_and_short_frames_change_nothing) {
  host::MemoryUart<1024> uart;
  inject::InjectionLink dev(uart);
  inject(uart, inject::id::kEncoders, [](protocol::PacketWriter& w) { w.s32(5); });  // 4 of 8 bytes
  inject(uart, 0x32, [](protocol::PacketWriter& w) { w.u16(1); });
  dev.poll(0);
  hal::Encoders& enc = dev;
  EXPECT_EQ(enc.counts(), (hal::EncoderCounts{0, 0}));
}

TEST(SimRelay, forwards_sim_commands_and_reports_the_injected_true_pose_after_the_next_sip) {
  host::MemoryUart<1024> link_uart;    // the injection link (UART1)
  host::MemoryUart<1024> client_uart;  // the client's link (UART0)
  inject::InjectionLink dev(link_uart);
  inject::SimRelay relay(link_uart);
  dev.set_listener(&relay);
  link::Link link(client_uart, arcos::kP3dxIdentity);
  arcos::SimHook& hook = relay;
  protocol::FrameDecoder link_decoder, client_decoder;

  // SIM_SET_POSE goes to the simulator with its arguments as received.
  const std::vector<std::uint8_t> pose_args{0, 0xDC, 0x05, 0, 0, 0x06, 0xFF, 0xFF, 0xFF, 0x5A, 0, 0, 0};
  hook.command({protocol::command::kSimSetPose, pose_args}, link);
  auto frames = drain(link_uart, link_decoder);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, inject::id::kSim);
  std::vector<std::uint8_t> want{protocol::command::kSimSetPose};
  want.insert(want.end(), pose_args.begin(), pose_args.end());
  EXPECT_EQ(frames[0].payload, want);

  // SIM_STAT 1: forwarded too; no SIMSTAT until the simulator's TRUEPOSE is in, then one after the next SIP.
  const std::vector<std::uint8_t> one{0x3B, 1, 0};
  hook.command({protocol::command::kSimStat, one}, link);
  EXPECT_EQ(drain(link_uart, link_decoder).size(), 1u);
  hook.after_sip(link);
  EXPECT_TRUE(drain(client_uart, client_decoder).empty());
  inject(link_uart, inject::id::kTruePose, [](protocol::PacketWriter& w) {
    w.s32(1500);
    w.s32(-250);
    w.s32(90);
    w.u16(100);
    w.u16(100);
  });
  dev.poll(0);
  EXPECT_EQ(relay.true_x_mm(), 1500);
  hook.after_sip(link);
  std::vector<std::uint8_t> bytes(256);
  const std::size_t n = client_uart.client_read(bytes);
  bytes.resize(n);
  ASSERT_GT(n, 3u);
  protocol::SimStat stat;
  ASSERT_EQ(protocol::decode_simstat(protocol::FrameView(bytes), stat), protocol::DecodeStatus::kOk);
  EXPECT_EQ(stat.true_x, 1500);
  EXPECT_EQ(stat.true_y, -250);
  EXPECT_EQ(stat.true_th, 90);
  hook.after_sip(link);  // SIM_STAT 1 is one packet
  EXPECT_EQ(client_uart.client_pending(), 0u);
}

}  // namespace
}  // namespace wmaze::firmware
