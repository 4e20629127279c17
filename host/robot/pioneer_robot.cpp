// robot::PioneerRobot: act = drive (v, w) for step_s of SIP time, stop, ask the IR board; then sonar avoidance.
#include "robot/pioneer_robot.hpp"

#include <cmath>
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

void PioneerRobot::recover() {
  ++reconnects_;
  if (arcos_->lost() && !arcos_->reconnect()) throw LinkError("pioneer: link lost and reconnecting failed");
  if (ir_->lost() && !ir_->reconnect()) throw LinkError("ir: link lost and reconnecting failed");
}

void PioneerRobot::wait_sips(int n) {
  for (int tries = 0; !arcos_->wait_sips(n); ++tries) {
    if (tries >= 2) throw LinkError("pioneer: no SIPs (link silent)");
    recover();
  }
  if (ir_->lost()) recover();
}

void PioneerRobot::halt() {
  arcos_->vel(0.0);
  arcos_->rvel(0.0);
  for (int i = 0; i < options_.stop_timeout_sips; ++i) {
    wait_sips(1);
    const ArcosState& s = arcos_->state();
    if (!s.moving && std::abs(s.left_mps) < 1e-3 && std::abs(s.right_mps) < 1e-3) return;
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
  arcos_->vel(0.0);
  arcos_->rvel(sign * options_.avoidance.turn_rate_rps);
  const double sip_s = arcos_->sip_cycle_s();
  const int max_sips = static_cast<int>(std::ceil(2.0 * std::numbers::pi / options_.avoidance.turn_rate_rps / sip_s));
  for (int i = 0; i < max_sips; ++i) {
    wait_sips(1);
    const FrontRanges r = front();
    if (wall_away_rad(r, options_.avoidance.max_range_m) >= options_.avoidance.away_rad) break;
  }
  halt();
  return true;
}

experiment::StepOutcome PioneerRobot::act(int action) {
  if (action < 0 || action >= static_cast<int>(options_.actions.size()))
    throw std::out_of_range("PioneerRobot::act: action " + std::to_string(action));
  ++steps_;
  const RobotAction& a = options_.actions[static_cast<std::size_t>(action)];
  ir_->arm();
  arcos_->vel(a.speed_mps);
  arcos_->rvel(a.turn_rate_rps);
  const int sips = std::max(1, static_cast<int>(std::lround(options_.step_s / arcos_->sip_cycle_s())));
  experiment::StepOutcome out;
  for (int i = 0; i < sips && !out.goal; ++i) {
    wait_sips(1);
    out.goal = ir_->platform();  // the board says so at once: stop on the platform
  }
  if (!options_.lab_timing || out.goal) halt();
  if (!out.goal) {
    // The level of a fresh IRSTATUS, in case the IRPLATFORM edge was lost.
    if (!ir_->wait_statuses(1)) recover();
    out.goal = ir_->platform();
  }
  if (out.goal) {
    halt();
    return out;
  }
  out.obstacle = avoid();
  return out;
}

void PioneerRobot::start_episode(const experiment::Pose& start) {
  halt();
  switch (options_.position_fix) {
    case PositionFix::kSimSetPose:
      arcos_->sim_set_pose(start.x_m, start.y_m, start.heading_rad);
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
      break;
    }
  }
  ir_->arm();
}

experiment::Pose PioneerRobot::pose() const { return estimate_.pose(arcos_->state()); }

}  // namespace wmaze::robot
