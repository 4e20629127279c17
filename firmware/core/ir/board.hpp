// ir::Board: the IR platform detector core (docs/protocol.md §5), driven by tick(now).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/core/ir/detector.hpp"
#include "firmware/core/link/link.hpp"
#include "firmware/hal/analog_in.hpp"
#include "firmware/hal/uart.hpp"

namespace wmaze::firmware::ir {

inline constexpr link::Identity kIrIdentity{"wmaze-ir", "IRBoard", "4ir"};
inline constexpr const char* kFirmwareVersion = "wmaze-ir 1.0";

struct BoardConfig {
  DetectorConfig detector{};
  std::uint16_t period_ms = 100;       // IRSTATUS period; 0 = events only
  std::uint16_t sample_period_ms = 10;  // fixed sampling rate of the four channels (100 Hz)
};

class Board {
 public:
  Board(hal::Uart& uart, hal::AnalogIn& sensors, const link::Identity& identity = kIrIdentity);

  void tick(std::uint32_t now_ms);

  // Link callbacks.
  void on_open(std::uint32_t now_ms);
  void on_close(std::uint32_t now_ms);
  void on_command(const link::Command& command, std::uint32_t now_ms);

  const link::Link& link() const { return link_; }
  // The inter-byte timeout of the client link, board ms (link::Link::set_inter_byte_timeout_ms).
  void set_inter_byte_timeout_ms(std::uint16_t ms) { link_.set_inter_byte_timeout_ms(ms); }
  const BoardConfig& config() const { return config_; }
  const DetectorState& state() const { return detector_.state(); }
  const std::array<std::uint8_t, kSensorCount>& levels() const { return levels_; }
  std::uint32_t platforms_sent() const { return platforms_sent_; }

 private:
  void sample(std::uint32_t now_ms);
  void send_status(std::uint32_t now_ms);
  void send_platform(std::uint32_t now_ms);
  void send_config();

  link::Link link_;
  hal::AnalogIn* sensors_;
  BoardConfig config_{};
  Detector detector_;
  std::array<std::uint8_t, kSensorCount> levels_{};
  bool sampled_ = false;
  std::uint32_t next_sample_ms_ = 0;
  std::uint32_t next_status_ms_ = 0;
  std::uint8_t status_seq_ = 0;
  std::uint8_t platform_seq_ = 0;
  std::uint32_t platforms_sent_ = 0;
};

}  // namespace wmaze::firmware::ir
