// sim::RobotBody: differential-drive arcs with sim/world's exact wall contact; sonar as the nearest wall in a cone.
#include "sim/devices/robot_body.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sim/world/avoidance.hpp"
#include "sim/world/kinematics.hpp"
#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/server_packets.hpp"
#include "wmaze/protocol/wire.hpp"

namespace wmaze::sim {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

RobotBody::RobotBody(const world::Scenario& scenario, const BodyOptions& options)
    : scenario_(&scenario), options_(options), rng_(options.noise_seed) {
  last_range_m_.fill(std::numeric_limits<double>::infinity());
  reset();
}

void RobotBody::reset() {
  ++placements_;
  pose_ = scenario_->starts.empty() ? world::Pose{scenario_->centre().x, scenario_->centre().y, 0.0}
                                    : scenario_->starts.front();
}

void RobotBody::set_pose(const world::Pose& pose) {
  ++placements_;
  pose_ = pose;
  pose_.heading_rad = world::wrap_angle(pose_.heading_rad);
  // Keep the body inside (as World::place does): push the centre out to the radius.
  for (const world::Wall& w : scenario_->walls) {
    const double d = w.inward_normal.x * pose_.x_m + w.inward_normal.y * pose_.y_m - w.offset_m;
    if (d < scenario_->robot_radius_m) {
      pose_.x_m += (scenario_->robot_radius_m - d) * w.inward_normal.x;
      pose_.y_m += (scenario_->robot_radius_m - d) * w.inward_normal.y;
    }
  }
}

void RobotBody::step(double dt_s) {
  const double left = enabled_ ? commanded_.left_mm_s / 1000.0 : 0.0;
  const double right = enabled_ ? commanded_.right_mm_s / 1000.0 : 0.0;
  const double v = 0.5 * (left + right);
  const double w = 0.5 * (right - left) * 1000.0 * options_.diff_conv;
  double t = dt_s;
  bool blocked = false;
  if (v != 0.0) {
    t = world::time_to_contact(*scenario_, pose_, v, w, dt_s, scenario_->robot_radius_m);
    blocked = t < dt_s;
  }
  world::Pose next = world::arc_end(pose_, v, w, t);
  double turned_rad = w * t;
  if (blocked) {
    // Against a wall the wheels still turn the body in place for the rest of the step.
    next = world::arc_end(next, 0.0, w, dt_s - t);
    turned_rad += w * (dt_s - t);
  }
  next.heading_rad = world::wrap_angle(next.heading_rad);
  pose_ = next;
  travelled_m_ += std::abs(v) * t;
  // The encoders see what the wheels did: translation while free, plus the turning.
  const double half_track_m = 1.0 / (options_.diff_conv * 1000.0);
  double dl = v * t - turned_rad * half_track_m;
  double dr = v * t + turned_rad * half_track_m;
  if (options_.slip_sd > 0.0) {
    dl *= 1.0 + options_.slip_sd * rng_.normal();
    dr *= 1.0 + options_.slip_sd * rng_.normal();
  }
  left_mm_ += dl * 1000.0;
  right_mm_ += dr * 1000.0;
  status_.left_stalled = status_.right_stalled = blocked;
  status_.front_bumpers = 0;
  status_.rear_bumpers = 0;
  if (blocked) press_bumpers();
}

// The body pushes against every wall it touches: the bumper segment facing each contact is pressed. Five at the
// front, spread over the half facing forward from the left (bit 0) to the right (bit 4), as the front sonar
// discs are numbered; five at the back from the right (bit 0) round to the left (bit 4), as the rear discs are.
void RobotBody::press_bumpers() {
  constexpr double kTouchM = 1e-4;
  constexpr int kSegments = 5;
  for (const world::Wall& w : scenario_->walls) {
    const double d = w.inward_normal.x * pose_.x_m + w.inward_normal.y * pose_.y_m - w.offset_m;
    if (d > scenario_->robot_radius_m + kTouchM) continue;
    // Where the wall is, seen from the robot: against its inward normal; in degrees, 0 ahead, + to the left.
    const double rel = world::wrap_angle(std::atan2(-w.inward_normal.y, -w.inward_normal.x) - pose_.heading_rad) / kDeg;
    if (std::abs(rel) <= 90.0) {
      const int i = std::clamp(static_cast<int>((90.0 - rel) / (180.0 / kSegments)), 0, kSegments - 1);
      status_.front_bumpers = static_cast<std::uint8_t>(status_.front_bumpers | 1u << i);
    } else {
      const double round = rel < 0.0 ? -rel - 90.0 : 270.0 - rel;  // 0 at the right, 90 behind, 180 at the left
      const int i = std::clamp(static_cast<int>(round / (180.0 / kSegments)), 0, kSegments - 1);
      status_.rear_bumpers = static_cast<std::uint8_t>(status_.rear_bumpers | 1u << i);
    }
  }
}

hal::EncoderCounts RobotBody::do_counts() const {
  auto ticks = [this](double mm) {
    return static_cast<std::int32_t>(static_cast<std::int64_t>(std::floor(mm * options_.ticks_per_mm)));
  };
  return {ticks(left_mm_), ticks(right_mm_)};
}

double RobotBody::sonar_range_m(int disc) {
  const world::SonarMount& m = world::kP3dxSonars[static_cast<std::size_t>(disc)];
  const double c = std::cos(pose_.heading_rad), s = std::sin(pose_.heading_rad);
  const world::Vec2 origin{pose_.x_m + c * m.x_m - s * m.y_m, pose_.y_m + s * m.x_m + c * m.y_m};
  double best = std::numeric_limits<double>::infinity();
  const int rays = std::max(1, options_.sonar_rays);
  for (int i = 0; i < rays; ++i) {
    const double frac = rays == 1 ? 0.0 : static_cast<double>(i) / (rays - 1) - 0.5;
    const double a = pose_.heading_rad + m.heading_rad + frac * options_.sonar_beam_rad;
    const world::Vec2 d{std::cos(a), std::sin(a)};
    for (const world::Wall& w : scenario_->walls) {
      const double towards = world::dot(w.inward_normal, d);
      if (towards >= 0.0) continue;  // parallel or moving away from this wall
      const double dist = (world::dot(w.inward_normal, origin) - w.offset_m) / -towards;
      if (dist >= 0.0) best = std::min(best, dist);
    }
  }
  if (options_.sonar_noise_m > 0.0 && std::isfinite(best)) best += options_.sonar_noise_m * rng_.normal();
  return std::clamp(best, options_.sonar_min_m, options_.sonar_max_m);
}

void RobotBody::do_fire(std::uint8_t disc) {
  if (disc >= 16) {
    pending_echo_ = false;
    return;
  }
  // The echo is taken at the firing pose; the scheduler collects it on its next tick.
  const double range_m = sonar_range_m(disc);
  last_range_m_[disc] = range_m;
  echo_ = {disc, static_cast<std::uint16_t>(std::lround(range_m * 1000.0))};
  pending_echo_ = true;
}

bool RobotBody::do_collect(hal::SonarEcho& out) {
  if (!pending_echo_) return false;
  pending_echo_ = false;
  out = echo_;
  return true;
}

bool RobotBody::over_platform() const {
  const world::Vec2 d{pose_.x_m - scenario_->platform.centre.x, pose_.y_m - scenario_->platform.centre.y};
  return world::norm(d) < scenario_->platform.radius_m;
}

std::uint8_t RobotBody::ir_level(int channel) const {
  if (channel < 0 || channel >= 4) return 0;
  const world::Vec2 o = options_.ir_offsets[static_cast<std::size_t>(channel)];
  const double c = std::cos(pose_.heading_rad), s = std::sin(pose_.heading_rad);
  const world::Vec2 p{pose_.x_m + c * o.x - s * o.y, pose_.y_m + s * o.x + c * o.y};
  const double r = world::norm(p - scenario_->platform.centre);
  return r < scenario_->platform.radius_m ? options_.ir_on_level : options_.ir_off_level;
}

void RobotBody::do_command(const firmware::link::Command& command, firmware::link::Link& link) {
  ++sim_commands_;
  switch (command.id) {
    case protocol::command::kSimSetPose: {
      protocol::PayloadReader r(command.payload);
      r.u8();  // the ignored argument type byte
      const double x_mm = r.s32(), y_mm = r.s32(), th_deg = r.s32();
      if (r.ok()) set_pose({x_mm / 1000.0, y_mm / 1000.0, th_deg * kDeg});
      break;
    }
    case protocol::command::kSimReset: reset(); break;
    case protocol::command::kSimStat: {
      const std::int32_t mode = command.int_arg(1);
      simstat_mode_ = mode >= 2 ? 2 : 0;
      if (mode == 1) send_simstat(link);
      break;
    }
    default: break;  // SIM_CTRL, SIM_MESSAGE, SIM_EXIT...: acknowledged by silence
  }
}

void RobotBody::do_after_sip(firmware::link::Link& link) {
  if (simstat_mode_ == 2) send_simstat(link);
}

void RobotBody::send_simstat(firmware::link::Link& link) {
  protocol::SimStat s;
  s.sim_interval = sim_interval_ms_;
  s.real_interval = real_interval_ms_;
  s.last_interval = real_interval_ms_;
  s.true_x = std::llround(pose_.x_m * 1000.0);
  s.true_y = std::llround(pose_.y_m * 1000.0);
  s.true_z = 0;
  s.true_th = std::llround(pose_.heading_rad / kDeg);
  s.fields_present = protocol::kSimStatRequiredFields;
  std::array<std::uint8_t, protocol::kMaxSendFrameBytes> out{};
  link.send({out.data(), protocol::encode_simstat(s, out)});
}

}  // namespace wmaze::sim
