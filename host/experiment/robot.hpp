// The one interface every experiment drives: a simulated or a real robot in the maze.
#pragma once

#include <Eigen/Core>
#include <stdexcept>

namespace wmaze::experiment {

// A pose in the arena frame, SI units (metres, radians, counter-clockwise from +x).
struct Pose {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
};

// Thrown by a robot when the episode under way cannot be a result (a link outage cut an action short, the platform
// was reported away from it...): the experiment discards the episode and, when it may, runs it again.
class EpisodeFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What one action did to the robot, as its sensors tell it.
struct StepOutcome {
  bool obstacle = false;  // the avoidance behaviour ran during this step
  bool goal = false;      // the platform detector fired after the action
};

// observe -> (state, choose happen in the learner) -> act, through one interface.
// Implementations: SimRobot (in-process world, host/app) and PioneerRobot (serial links).
class Robot {
 public:
  virtual ~Robot() = default;

  // Length of the perceptual vector (18 bins per camera).
  [[nodiscard]] virtual int perception_size() const = 0;
  // The perceptual vector at the current pose (panel heights in pixels, 0 for empty bins).
  virtual void perceive(Eigen::VectorXf& out) = 0;
  // Execute action 0..4 (hard left, left, forward, right, hard right) for one step.
  virtual StepOutcome act(int action) = 0;
  // Put the robot at the start of an episode (simulator: exactly; real robot: drive there).
  virtual void start_episode(const Pose& start) = 0;
  // Best knowledge of the pose, for logging and place cells; the learner never sees it.
  [[nodiscard]] virtual Pose pose() const = 0;
  // Move the hidden platform (the non-stationary experiments of §4.2.2; arena frame, metres). A robot whose
  // platform cannot be moved from here (a real one) refuses loudly rather than silently keeping the old goal.
  virtual void set_goal(double /*x_m*/, double /*y_m*/) {
    throw std::logic_error("Robot::set_goal: this robot cannot move its platform");
  }
};

}  // namespace wmaze::experiment
