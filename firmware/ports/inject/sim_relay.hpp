// inject::SimRelay: the MobileSim commands (SIM_SET_POSE, SIM_RESET, SIM_STAT...) of an ARCOS image under a
// simulator, over the injection link.
//
// Board -> simulator:
//   0xAA SIM       u8 command ID, then the command's payload as received   every SIM_* command (224-239) while open
// Simulator -> board:
//   0xA4 TRUEPOSE  s32 x mm, s32 y mm, s32 heading deg, u16 sim interval ms, u16 real interval ms
//                  the simulated robot's true pose (what SIMSTAT reports), sent by the simulator as it changes
// The simulator answers every forwarded command with a TRUEPOSE. SIM_STAT 1 sends one SIMSTAT (0x62) after the
// first SIP once that answer is in, SIM_STAT 2 one after every SIP (the simulator then keeps the pose coming), 0
// stops; every other SIM_* command is only forwarded (the simulator moves its robot; the board's odometry is as is).
#pragma once

#include <cstdint>
#include <span>

#include "firmware/core/arcos/server.hpp"
#include "firmware/hal/uart.hpp"
#include "firmware/ports/inject/injection_link.hpp"

namespace wmaze::firmware::inject {

class SimRelay final : public arcos::SimHook, public FrameListener {
 public:
  // `uart` is the injection link's UART; call link.set_listener(&relay) so TRUEPOSE frames arrive here.
  explicit SimRelay(hal::Uart& uart) : uart_(&uart) {}

  std::int32_t true_x_mm() const { return x_mm_; }
  std::int32_t true_y_mm() const { return y_mm_; }
  std::int32_t true_heading_deg() const { return heading_deg_; }
  std::uint8_t simstat_mode() const { return simstat_mode_; }

 private:
  // arcos::SimHook
  void do_command(const link::Command& command, link::Link& link) override;
  void do_after_sip(link::Link& link) override;
  void do_session_reset() override { simstat_mode_ = 0; }
  // FrameListener
  void do_frame(std::uint8_t frame_id, std::span<const std::uint8_t> payload) override;
  [[gnu::noinline]] void forward(const link::Command& command) const;
  [[gnu::noinline]] void send_simstat(link::Link& link) const;

  hal::Uart* uart_;
  std::int32_t x_mm_ = 0;
  std::int32_t y_mm_ = 0;
  std::int32_t heading_deg_ = 0;
  std::uint16_t sim_interval_ms_ = 100;
  std::uint16_t real_interval_ms_ = 100;
  std::uint8_t simstat_mode_ = 0;  // 0 off, 1 one (pending), 2 one per SIP
  bool fresh_ = false;             // a TRUEPOSE arrived since the last SIM command
};

}  // namespace wmaze::firmware::inject
