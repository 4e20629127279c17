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
  // An action counts as under way when the SIPs' speeds are this close to the commanded ones (VEL/RVEL are sent
  // again when not, as a lost command leaves the previous speeds).
  // --position-fix wall: how far from the start the estimate may be once the drive there ended.
  double wall_start_tolerance_m = 0.05;
  double wall_start_tolerance_rad = 0.05;
  double speed_tolerance_mps = 0.1;
  double turn_tolerance_rps = 0.1;
  // kSimSetPose: where the platform is, so that a detection is checked against SIMSTAT's true pose (the robot's
  // centre within radius + margin of the platform's); nullopt: no check.
  struct Platform {
    double x_m = 0.0, y_m = 0.0, radius_m = 0.0, margin_m = 0.0;
  };
  std::optional<Platform> platform;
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
  // Waits n SIPs; on a lost or silent link reconnects (see recover).
  void wait_sips(int n);
  // Reconnects the device that failed (LinkError when that fails within the reconnect window), then throws
  // EpisodeFault: the action under way was cut short, so the episode is not a result.
  enum class Device { kPioneer, kIr };
  [[noreturn]] void recover(Device failed);
  void halt();
  bool avoid();
  // Sends the speeds and remembers them, for check_speeds.
  void drive(double speed_mps, double turn_rate_rps);
  // Once the speeds can have been reached after drive() (up to three times): when the SIPs' speeds are not the
  // commanded ones (and no wheel is stalled), sends them again; true when it did.
  bool check_speeds();
  // SIP cycles an action resent at this point still has to run: what the odometry since `from` has not done of it.
  [[nodiscard]] std::uint64_t remaining_sips(const RobotAction& a, const ArcosState& from, std::uint64_t step_sips) const;
  // The motors-enabled bit before motion (ENABLE again while clear).
  void ensure_enabled();
  // kSimSetPose with a platform: a detection away from the platform is an EpisodeFault.
  void check_goal();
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
  RobotAction commanded_{};
  int check_every_ = 3;  // SIP cycles between checks of the speeds after drive()
  std::uint64_t next_check_ = 0;
  int checks_left_ = 0;
};

}  // namespace wmaze::robot
