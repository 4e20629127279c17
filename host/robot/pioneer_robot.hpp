// robot::PioneerRobot: the Robot interface over the ARCOS client, the IR-board client and a camera source.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "experiment/robot.hpp"
#include "robot/arcos_client.hpp"
#include "robot/behaviours.hpp"
#include "robot/ir_client.hpp"
#include "robot/position_fix.hpp"

namespace wmaze::robot {

// One action: constant speeds for the step (SI units).
struct RobotAction {
  double speed_mps = 0.0;
  double turn_rate_rps = 0.0;
};

enum class PositionFix {
  kSimSetPose,  // MobileSim's SIM_SET_POSE: exact, only where the server offers it
  kNone,        // leave the robot where it is (the operator places it)
  kWall,        // §3.3: turn to 135 deg, wall, corner, fix from the sonars, drive to the start (any ARCOS robot)
};

struct PioneerOptions {
  std::vector<RobotAction> actions;  // 5 for the thesis
  double step_s = 1.0;               // robot time per action, counted in SIPs
  // §3.2.2.1's lab timing: the robot is not stopped between actions (the step is the same robot time).
  bool lab_timing = false;
  AvoidanceRule avoidance{};
  PositionFix position_fix = PositionFix::kSimSetPose;
  // kWall: the arena (the walls the fix runs into), the behaviour's parameters, and where the robot stands
  // when the run begins (the estimate starts there; the scenario's first start, where wmaze-sim puts it).
  ArenaBox arena{};
  WallFixOptions wall_fix{};
  std::optional<experiment::Pose> initial_pose;
  int stop_timeout_sips = 30;  // how long to wait for the robot to come to rest
};

class PioneerRobot final : public experiment::Robot {
 public:
  using Camera = std::function<std::vector<float>()>;

  PioneerRobot(ArcosClient& arcos, IrClient& ir, Camera camera, int perception_size, PioneerOptions options);

  [[nodiscard]] int perception_size() const override { return perception_size_; }
  void perceive(Eigen::VectorXf& out) override;
  experiment::StepOutcome act(int action) override;
  void start_episode(const experiment::Pose& start) override;
  [[nodiscard]] experiment::Pose pose() const override;

  // Counters for the report.
  [[nodiscard]] std::uint64_t steps() const { return steps_; }
  [[nodiscard]] std::uint64_t avoidances() const { return avoidances_; }
  [[nodiscard]] std::uint64_t reconnects() const { return reconnects_; }
  [[nodiscard]] double robot_time_s() const { return arcos_->state().robot_time_s; }
  // kWall: how many fixes ran, their robot time (fix and drive to the start), and the latest.
  [[nodiscard]] std::uint64_t fixes() const { return fixes_; }
  [[nodiscard]] double fix_robot_s() const { return fix_robot_s_; }
  [[nodiscard]] const std::optional<WallFixResult>& last_fix() const { return last_fix_; }

 private:
  // Waits n SIPs; on a lost link reconnects both devices (throws LinkError when that fails).
  void wait_sips(int n);
  void recover();
  void halt();
  bool avoid();
  [[nodiscard]] FrontRanges front() const;

  ArcosClient* arcos_;
  IrClient* ir_;
  Camera camera_;
  int perception_size_;
  PioneerOptions options_;
  // pose() = the last start placed (sim, none) or the last fix (wall), plus the odometry since.
  PoseEstimate estimate_;
  std::uint64_t fixes_ = 0;
  double fix_robot_s_ = 0.0;
  std::optional<WallFixResult> last_fix_;
  std::uint64_t steps_ = 0;
  std::uint64_t avoidances_ = 0;
  std::uint64_t reconnects_ = 0;
};

}  // namespace wmaze::robot
