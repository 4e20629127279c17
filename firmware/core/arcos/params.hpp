// The P3-DX-SH operating parameters of the ARCOS server (FLASH defaults and their top limits, docs/arcos.md §4.2, §5.1).
#pragma once

#include <cstdint>

namespace wmaze::firmware::arcos {

struct Params {
  // Absolute maxima ("Top" values of the real P3DX-SH CONFIG sample, docs/arcos.md §4.2).
  std::uint16_t trans_vel_top_mm_s = 1000;
  std::uint16_t rot_vel_top_deg_s = 360;
  std::uint16_t trans_acc_top_mm_s2 = 2000;
  std::uint16_t rot_acc_top_deg_s2 = 300;
  // Working limits after OPEN (AMRISim session defaults clamped to the tops, docs/arcos.md §5.1).
  std::uint16_t trans_vel_max_mm_s = 1000;
  std::uint16_t trans_accel_mm_s2 = 300;
  std::uint16_t trans_decel_mm_s2 = 300;
  std::uint16_t rot_vel_max_deg_s = 150;
  std::uint16_t rot_accel_deg_s2 = 100;
  std::uint16_t rot_decel_deg_s2 = 100;
  // Session timing.
  std::uint16_t sip_cycle_ms = 100;
  std::uint16_t watchdog_ms = 2000;
  std::uint8_t sonar_cycle_ms = 40;
  // Odometry: encoder ticks per mm of wheel travel, and the DiffConvFactor (rad/s per mm/s of (R-L)/2).
  std::uint16_t ticks_per_mm = 128;
  float diff_conv = 0.0056f;
  // VEL2 units in mm/s.
  std::uint8_t vel2_divisor = 20;
  std::uint16_t rev_count = 16570;
};

}  // namespace wmaze::firmware::arcos
