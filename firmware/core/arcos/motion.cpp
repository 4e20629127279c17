// arcos::Motion: the trapezoidal speed profile behind VEL/RVEL/VEL2/MOVE/HEAD, limited by SETA/SETRA/SETV/SETRV.
#include "firmware/core/arcos/motion.hpp"

#include <cmath>
#include <numbers>

namespace wmaze::firmware::arcos {
namespace {

constexpr float kMoveToleranceMm = 1.0f;
constexpr float kHeadingToleranceDeg = 0.5f;
constexpr float kAtRest = 0.5f;  // mm/s or deg/s below which a speed counts as zero

float clamp_abs(float value, float limit) { return value > limit ? limit : (value < -limit ? -limit : value); }
float sign(float value) { return value < 0.0f ? -1.0f : 1.0f; }

std::int16_t to_wheel(float mm_s) {
  const float clamped = clamp_abs(mm_s, 32767.0f);
  return static_cast<std::int16_t>(std::lround(clamped));
}

}  // namespace

float wrap_deg(float deg) {
  while (deg > 180.0f) deg -= 360.0f;
  while (deg <= -180.0f) deg += 360.0f;
  return deg;
}

void Motion::set_velocity(float v_mm_s) {
  if (trans_mode_ == TransMode::kWheels) {
    v_ = (left_ + right_) * 0.5f;
    w_ = (right_ - left_) * 0.5f * params_->diff_conv * 180.0f / std::numbers::pi_v<float>;
    w_set_ = 0.0f;
    rot_mode_ = RotMode::kVelocity;
  }
  trans_mode_ = TransMode::kVelocity;
  v_set_ = clamp_abs(v_mm_s, params_->trans_vel_max_mm_s);
}

void Motion::set_rot_velocity(float w_deg_s) {
  if (trans_mode_ == TransMode::kWheels) {
    v_ = (left_ + right_) * 0.5f;
    w_ = (right_ - left_) * 0.5f * params_->diff_conv * 180.0f / std::numbers::pi_v<float>;
    v_set_ = 0.0f;
    trans_mode_ = TransMode::kVelocity;
  }
  rot_mode_ = RotMode::kVelocity;
  w_set_ = clamp_abs(w_deg_s, params_->rot_vel_max_deg_s);
}

void Motion::set_wheels(float left_mm_s, float right_mm_s) {
  if (trans_mode_ != TransMode::kWheels) {
    // Continue from the wheel speeds the (v, w) profile was producing.
    const float half_diff = w_ * std::numbers::pi_v<float> / 180.0f / params_->diff_conv;
    left_ = v_ - half_diff;
    right_ = v_ + half_diff;
  }
  trans_mode_ = TransMode::kWheels;
  rot_mode_ = RotMode::kVelocity;
  left_set_ = clamp_abs(left_mm_s, params_->trans_vel_max_mm_s);
  right_set_ = clamp_abs(right_mm_s, params_->trans_vel_max_mm_s);
}

void Motion::move(float distance_mm, const PoseFeedback& pose) {
  if (trans_mode_ == TransMode::kWheels) set_velocity(0.0f);
  trans_mode_ = TransMode::kMove;
  move_goal_mm_ = pose.distance_mm + distance_mm;
  move_done_ = false;
}

void Motion::head(float heading_deg) {
  if (trans_mode_ == TransMode::kWheels) set_velocity(0.0f);
  rot_mode_ = RotMode::kHeading;
  heading_goal_deg_ = wrap_deg(heading_deg);
  head_done_ = false;
}

void Motion::turn_by(float delta_deg, const PoseFeedback& pose) { head(pose.heading_deg + delta_deg); }

void Motion::stop() {
  if (trans_mode_ == TransMode::kWheels) set_velocity(0.0f);
  trans_mode_ = TransMode::kVelocity;
  rot_mode_ = RotMode::kVelocity;
  v_set_ = 0.0f;
  w_set_ = 0.0f;
  move_done_ = true;
  head_done_ = true;
}

void Motion::e_stop() {
  stop();
  v_ = w_ = left_ = right_ = 0.0f;
}

bool Motion::moving() const {
  const auto nonzero = [](float value) { return std::fabs(value) > kAtRest; };
  if (nonzero(v_) || nonzero(w_)) return true;
  if (trans_mode_ == TransMode::kWheels) return nonzero(left_) || nonzero(right_) || nonzero(left_set_) || nonzero(right_set_);
  if (trans_mode_ == TransMode::kMove && !move_done_) return true;
  if (rot_mode_ == RotMode::kHeading && !head_done_) return true;
  return nonzero(v_set_) || nonzero(w_set_);
}

float Motion::ramp(float current, float target, float accel, float decel, float dt_s) const {
  // Speeding up (away from zero, same direction) uses the acceleration, anything else the deceleration.
  const bool speeding_up = (current >= 0.0f && target > current) || (current <= 0.0f && target < current);
  const float step = (speeding_up ? accel : decel) * dt_s;
  if (target > current) return current + step < target ? current + step : target;
  return current - step > target ? current - step : target;
}

hal::WheelSpeeds Motion::step(float dt_s, const PoseFeedback& pose) {
  const Params& p = *params_;
  const float v_max = p.trans_vel_max_mm_s;
  const float w_max = p.rot_vel_max_deg_s;

  if (trans_mode_ == TransMode::kWheels) {
    const float left_target = held_ ? 0.0f : clamp_abs(left_set_, v_max);
    const float right_target = held_ ? 0.0f : clamp_abs(right_set_, v_max);
    left_ = ramp(left_, left_target, p.trans_accel_mm_s2, p.trans_decel_mm_s2, dt_s);
    right_ = ramp(right_, right_target, p.trans_accel_mm_s2, p.trans_decel_mm_s2, dt_s);
    return {to_wheel(left_), to_wheel(right_)};
  }

  float v_target = clamp_abs(v_set_, v_max);
  if (trans_mode_ == TransMode::kMove) {
    const float remaining = move_goal_mm_ - pose.distance_mm;
    if (!move_done_ && std::fabs(remaining) <= kMoveToleranceMm) move_done_ = true;
    if (!move_done_ && v_ != 0.0f && sign(remaining) != sign(v_) && std::fabs(v_) > kAtRest) move_done_ = true;
    if (move_done_) {
      v_target = 0.0f;
    } else {
      const float braking = std::sqrt(2.0f * static_cast<float>(p.trans_decel_mm_s2) * std::fabs(remaining));
      v_target = sign(remaining) * (braking < v_max ? braking : v_max);
    }
  }
  float w_target = clamp_abs(w_set_, w_max);
  if (rot_mode_ == RotMode::kHeading) {
    const float error = wrap_deg(heading_goal_deg_ - pose.heading_deg);
    if (std::fabs(error) <= kHeadingToleranceDeg) {
      w_target = 0.0f;
      if (std::fabs(w_) <= p.rot_decel_deg_s2 * dt_s + kAtRest) head_done_ = true;
    } else {
      const float braking = std::sqrt(2.0f * static_cast<float>(p.rot_decel_deg_s2) * std::fabs(error));
      w_target = sign(error) * (braking < w_max ? braking : w_max);
      if (std::fabs(error) > 2.0f * kHeadingToleranceDeg) head_done_ = false;
    }
  }
  if (held_) v_target = w_target = 0.0f;

  v_ = ramp(v_, v_target, p.trans_accel_mm_s2, p.trans_decel_mm_s2, dt_s);
  w_ = ramp(w_, w_target, p.rot_accel_deg_s2, p.rot_decel_deg_s2, dt_s);
  const float half_diff = w_ * std::numbers::pi_v<float> / 180.0f / p.diff_conv;
  return {to_wheel(v_ - half_diff), to_wheel(v_ + half_diff)};
}

}  // namespace wmaze::firmware::arcos
