// arcos::Odometry: midpoint integration of the differential-drive pose from encoder deltas.
#include "firmware/core/arcos/odometry.hpp"

#include <cmath>
#include <numbers>

namespace wmaze::firmware::arcos {
namespace {


float wrap_rad(float rad) {
  while (rad > std::numbers::pi_v<float>) rad -= 2.0f * std::numbers::pi_v<float>;
  while (rad <= -std::numbers::pi_v<float>) rad += 2.0f * std::numbers::pi_v<float>;
  return rad;
}

std::uint16_t wrap15(float mm) {
  const auto whole = static_cast<std::int32_t>(std::lround(mm));
  return static_cast<std::uint16_t>(static_cast<std::uint32_t>(whole) & 0x7FFFu);
}

}  // namespace

void Odometry::update(hal::EncoderCounts counts) {
  if (!primed_) {
    last_ = counts;
    primed_ = true;
    return;
  }
  // Unsigned subtraction, so a counter wrapping modulo 2^32 still gives the right delta.
  const auto d_left = static_cast<std::int32_t>(static_cast<std::uint32_t>(counts.left) - static_cast<std::uint32_t>(last_.left));
  const auto d_right = static_cast<std::int32_t>(static_cast<std::uint32_t>(counts.right) - static_cast<std::uint32_t>(last_.right));
  last_ = counts;
  if (d_left == 0 && d_right == 0) return;
  const float left_mm = static_cast<float>(d_left) / static_cast<float>(ticks_per_mm_);
  const float right_mm = static_cast<float>(d_right) / static_cast<float>(ticks_per_mm_);
  const float ds = 0.5f * (left_mm + right_mm);
  const float dth = 0.5f * (right_mm - left_mm) * diff_conv_;
  const float mid = th_rad_ + 0.5f * dth;
  x_mm_ += ds * std::cos(mid);
  y_mm_ += ds * std::sin(mid);
  th_rad_ = wrap_rad(th_rad_ + dth);
  distance_mm_ += ds;
}

void Odometry::reset_pose() {
  x_mm_ = 0.0f;
  y_mm_ = 0.0f;
  th_rad_ = 0.0f;
}

float Odometry::heading_deg() const { return th_rad_ * 180.0f / std::numbers::pi_v<float>; }

std::uint16_t Odometry::x_arcos() const { return wrap15(x_mm_); }
std::uint16_t Odometry::y_arcos() const { return wrap15(y_mm_); }
std::int16_t Odometry::th_arcos() const { return angle_to_arcos(th_rad_); }

std::int16_t Odometry::angle_to_arcos(float rad) {
  auto units = static_cast<std::int32_t>(std::lround(wrap_rad(rad) * 4096.0f / (2.0f * std::numbers::pi_v<float>)));
  if (units >= 2048) units -= 4096;
  if (units < -2048) units += 4096;
  return static_cast<std::int16_t>(units);
}

}  // namespace wmaze::firmware::arcos
