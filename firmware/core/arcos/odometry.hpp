// arcos::Odometry: pose integrated from the wheel encoders, kept in mm/rad and reported in ARCOS units.
#pragma once

#include <cstdint>

#include "firmware/core/arcos/params.hpp"
#include "firmware/hal/encoders.hpp"

namespace wmaze::firmware::arcos {

class Odometry {
 public:
  // ticks_per_mm: encoder resolution; diff_conv: ARCOS DiffConvFactor, so the wheel track is 2 / diff_conv mm.
  Odometry(std::uint16_t ticks_per_mm, float diff_conv) : ticks_per_mm_(ticks_per_mm), diff_conv_(diff_conv) {}

  // Takes new encoder counts; the first call only latches them.
  void update(hal::EncoderCounts counts);
  // SETO: pose back to 0, 0, 0 (the path length for MOVE is kept).
  void reset_pose();

  float x_mm() const { return x_mm_; }
  float y_mm() const { return y_mm_; }
  float heading_rad() const { return th_rad_; }  // (-pi, pi]
  float heading_deg() const;
  float distance_mm() const { return distance_mm_; }  // signed path length since power-up

  // ARCOS wire encodings (docs/arcos.md §4.1): x, y mod 2^15; theta in 4096ths of a turn in [-2048, 2047].
  std::uint16_t x_arcos() const;
  std::uint16_t y_arcos() const;
  std::int16_t th_arcos() const;
  static std::int16_t angle_to_arcos(float rad);

 private:
  std::uint16_t ticks_per_mm_;
  float diff_conv_;
  bool primed_ = false;
  hal::EncoderCounts last_{};
  float x_mm_ = 0.0f;
  float y_mm_ = 0.0f;
  float th_rad_ = 0.0f;
  float distance_mm_ = 0.0f;
};

}  // namespace wmaze::firmware::arcos
