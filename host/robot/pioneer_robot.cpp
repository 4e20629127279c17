// robot::PioneerRobot: act = drive (v, w) for step_s of SIP time, stop, ask the IR board; then sonar avoidance.
#include "robot/pioneer_robot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace wmaze::robot {

PioneerRobot::PioneerRobot(ArcosClient& arcos, IrClient& ir, Camera camera, int perception_size,
                           PioneerOptions options)
    : arcos_(&arcos), ir_(&ir), camera_(std::move(camera)), perception_size_(perception_size),
      options_(std::move(options)) {
  if (options_.actions.empty()) throw std::invalid_argument("PioneerRobot: no actions");
  if (options_.position_fix == PositionFix::kWall) {
    if (!options_.initial_pose) throw std::invalid_argument("PioneerRobot: the wall position fix needs the initial pose");
    if (!(options_.arena.x_max > options_.arena.x_min && options_.arena.y_max > options_.arena.y_min))
      throw std::invalid_argument("PioneerRobot: the wall position fix needs the arena's size");
  }
  if (options_.initial_pose) estimate_.reset(*options_.initial_pose, arcos_->state());
}

void PioneerRobot::perceive(Eigen::VectorXf& out) {
  const std::vector<float> v = camera_();
  if (static_cast<int>(v.size()) != perception_size_)
    throw LinkError("camera: frame of " + std::to_string(v.size()) + " values, expected " +
                    std::to_string(perception_size_));
  out = Eigen::Map<const Eigen::VectorXf>(v.data(), static_cast<Eigen::Index>(v.size()));
}

void PioneerRobot::recover(Device failed) {
  ++reconnects_;
  // A silent link (no SIPs or statuses for the timeout) is as dead as a hung-up one: open it again.
  if ((failed == Device::kPioneer || arcos_->lost()) && !arcos_->reconnect())
    throw LinkError("pioneer: link lost and reconnecting failed within the reconnect window");
  if ((failed == Device::kIr || ir_->lost()) && !ir_->reconnect())
    throw LinkError("ir: link lost and reconnecting failed within the reconnect window");
  throw experiment::EpisodeFault("link lost and reconnected: the action under way was cut short");
}

void PioneerRobot::wait_sips(int n) {
  if (!arcos_->wait_sips(n)) recover(Device::kPioneer);
  if (ir_->lost()) recover(Device::kIr);
}

void PioneerRobot::halt() {
  if (!arcos_->halt(options_.stop_timeout_sips)) recover(Device::kPioneer);
}

void PioneerRobot::ensure_enabled() {
  if (!arcos_->ensure_motors_enabled()) recover(Device::kPioneer);
}

void PioneerRobot::drive(double speed_mps, double turn_rate_rps) {
  check_every_ = arcos_->sips_to_reach(speed_mps, turn_rate_rps);
  next_check_ = arcos_->state().cycles + static_cast<std::uint64_t>(check_every_);
  checks_left_ = 3;  // a robot that never follows is not retried for ever
  commanded_ = {speed_mps, turn_rate_rps};
  if (!arcos_->set_speeds(speed_mps, turn_rate_rps)) recover(Device::kPioneer);
}

bool PioneerRobot::check_speeds() {
  const ArcosState& st = arcos_->state();
  if (checks_left_ <= 0 || st.cycles < next_check_) return false;
  --checks_left_;
  next_check_ = st.cycles + static_cast<std::uint64_t>(check_every_);
  if (st.left_stalled || st.right_stalled) return false;  // against a wall the wheels do not follow the command
  const double v = 0.5 * (st.left_mps + st.right_mps);
  if (std::abs(v - commanded_.speed_mps) <= options_.speed_tolerance_mps &&
      std::abs(st.rot_vel_rps - commanded_.turn_rate_rps) <= options_.turn_tolerance_rps)
    return false;
  ++arcos_->session().stats().motion_retries;
  // A resend that did not help either: a working limit may have changed (ArcosClient::ensure_limits).
  if (checks_left_ <= 1 && !arcos_->ensure_limits()) recover(Device::kPioneer);
  if (!arcos_->set_speeds(commanded_.speed_mps, commanded_.turn_rate_rps)) recover(Device::kPioneer);
  return true;
}

void PioneerRobot::check_goal() {
  if (!options_.platform || options_.position_fix != PositionFix::kSimSetPose) return;
  std::optional<protocol::SimStat> s;
  // SIMSTAT is long (a byte lost in 50 loses it): asked more often than a short command is sent.
  for (int ask = 0; ask < 4 * arcos_->options().command_tries && !s; ++ask) {
    if (arcos_->lost()) recover(Device::kPioneer);
    if (ask > 1) arcos_->session().flush_device();
    s = arcos_->sim_stat_within(arcos_->options().confirm_sips);
  }
  if (!s) throw LinkError("pioneer: no SIMSTAT reply: the platform detection cannot be confirmed");
  const PioneerOptions::Platform& p = *options_.platform;
  const double d = std::hypot(static_cast<double>(s->true_x) / 1000.0 - p.x_m, static_cast<double>(s->true_y) / 1000.0 - p.y_m);
  if (d > p.radius_m + p.margin_m) {
    char why[160];
    std::snprintf(why, sizeof why, "the IR board reported the platform with the robot %.2f m from its centre (radius %.2f m)",
                  d, p.radius_m);
    throw experiment::EpisodeFault(why);
  }
}

FrontRanges PioneerRobot::front() const {
  FrontRanges r{};
  for (int i = 0; i < kFrontSonarCount; ++i) r[static_cast<std::size_t>(i)] = arcos_->state().sonar_m[static_cast<std::size_t>(i)];
  return r;
}

bool PioneerRobot::avoid() {
  if (!avoidance_needed(front(), options_.avoidance)) return false;
  ++avoidances_;
  const int sign = avoidance_turn_sign(front());
  ensure_enabled();
  drive(0.0, sign * options_.avoidance.turn_rate_rps);
  const double sip_s = arcos_->sip_cycle_s();
  const auto max_sips = static_cast<std::uint64_t>(std::ceil(2.0 * std::numbers::pi / options_.avoidance.turn_rate_rps / sip_s));
  for (std::uint64_t until = arcos_->state().cycles + max_sips; arcos_->state().cycles < until;) {
    wait_sips(1);
    if (check_speeds()) until = arcos_->state().cycles + max_sips;  // the turn starts again from the resent command
    const FrontRanges r = front();
    if (wall_away_rad(r, options_.avoidance.max_range_m) >= options_.avoidance.away_rad) break;
  }
  halt();
  return true;
}

std::uint64_t PioneerRobot::remaining_sips(const RobotAction& a, const ArcosState& from, std::uint64_t step_sips) const {
  // The part of the move done so far, by odometry: the distance travelled for an action that drives (a move
  // never carries the robot farther than one move should, which the episode's floor relies on), the angle
  // turned for one that only turns.
  const ArcosState& now = arcos_->state();
  const double step_s = static_cast<double>(step_sips) * arcos_->sip_cycle_s();
  double done = 0.0;
  if (std::abs(a.speed_mps) > 1e-9) {
    done = std::hypot(now.x_m - from.x_m, now.y_m - from.y_m) / (std::abs(a.speed_mps) * step_s);
  } else if (std::abs(a.turn_rate_rps) > 1e-9) {
    done = std::abs(std::remainder(now.heading_rad - from.heading_rad, 2.0 * std::numbers::pi)) /
           (std::abs(a.turn_rate_rps) * step_s);
  }
  const double left = std::clamp(1.0 - done, 0.0, 1.0);
  return static_cast<std::uint64_t>(std::ceil(left * static_cast<double>(step_sips)));
}

experiment::StepOutcome PioneerRobot::act(int action) {
  if (action < 0 || action >= static_cast<int>(options_.actions.size()))
    throw std::out_of_range("PioneerRobot::act: action " + std::to_string(action));
  ++steps_;
  const RobotAction& a = options_.actions[static_cast<std::size_t>(action)];
  ensure_enabled();
  ir_->arm();
  drive(a.speed_mps, a.turn_rate_rps);
  // The step is counted in SIP cycles (received or lost SIPs), i.e. robot time.
  const auto step_sips = static_cast<std::uint64_t>(std::max(1L, std::lround(options_.step_s / arcos_->sip_cycle_s())));
  const std::uint64_t start = arcos_->state().cycles;
  const ArcosState from = arcos_->state();
  std::uint64_t until = start + step_sips;
  experiment::StepOutcome out;
  while (arcos_->state().cycles < until && !out.goal) {
    wait_sips(1);
    if (!arcos_->state().motors_enabled)
      throw experiment::EpisodeFault("the motors were disabled during an action (SIP flag)");
    out.goal = ir_->platform();  // the board says so at once: stop on the platform
    // A lost VEL/RVEL left other speeds: sent again, and the step runs on for what it has not done yet.
    if (!out.goal && arcos_->state().cycles < start + step_sips && check_speeds())
      until = arcos_->state().cycles + remaining_sips(a, from, step_sips);
  }
  if (!options_.lab_timing || out.goal) halt();
  if (!out.goal) {
    // The level of a fresh IRSTATUS, in case the IRPLATFORM edge was lost.
    if (!ir_->wait_statuses(1)) recover(Device::kIr);
    out.goal = ir_->platform();
  }
  if (out.goal) {
    halt();
    check_goal();
    return out;
  }
  out.obstacle = avoid();
  return out;
}

void PioneerRobot::start_episode(const experiment::Pose& start) {
  halt();
  switch (options_.position_fix) {
    case PositionFix::kSimSetPose:
      // SIMSTAT confirms the placement (a lost SIM_SET_POSE would start the episode where the last one ended).
      if (!arcos_->place(start.x_m, start.y_m, start.heading_rad)) recover(Device::kPioneer);
      // Let the sonar ring see the new surroundings before the first decision (two sweeps of the front).
      wait_sips(8);
      estimate_.reset(start, arcos_->state());
      break;
    case PositionFix::kNone: estimate_.reset(start, arcos_->state()); break;
    case PositionFix::kWall: {
      WallPositionFix behaviour(*arcos_, [this](int n) { wait_sips(n); }, options_.arena, options_.wall_fix);
      last_fix_ = behaviour.run(estimate_, start);
      ++fixes_;
      fix_robot_s_ += last_fix_->robot_s;
      wait_sips(8);
      // No true pose on a real robot: the estimate the fix left must show the start, or the episode would
      // begin elsewhere (a lost command on the drive there); it is then a faulty episode, redone.
      const experiment::Pose at = estimate_.pose(arcos_->state());
      const double off_m = std::hypot(at.x_m - start.x_m, at.y_m - start.y_m);
      const double off_rad = std::abs(std::remainder(at.heading_rad - start.heading_rad, 2.0 * std::numbers::pi));
      if (off_m > options_.wall_start_tolerance_m || off_rad > options_.wall_start_tolerance_rad) {
        char why[200];
        std::snprintf(why, sizeof why,
                      "after the wall position fix the estimate is (%.3f, %.3f, %.1f deg), not the start (%.3f, "
                      "%.3f, %.1f deg)",
                      at.x_m, at.y_m, at.heading_rad * 180.0 / std::numbers::pi, start.x_m, start.y_m,
                      start.heading_rad * 180.0 / std::numbers::pi);
        throw experiment::EpisodeFault(why);
      }
      break;
    }
  }
  // A fresh IRSTATUS level (not the one from where the last episode ended) before the detection window opens.
  if (!ir_->wait_statuses(2)) recover(Device::kIr);
  ir_->arm();
}

experiment::Pose PioneerRobot::pose() const { return estimate_.pose(arcos_->state()); }

}  // namespace wmaze::robot
