// SimRobot: the Robot interface over the in-process simulated world (no threads, no I/O): the fast path.
#pragma once

#include <cstdint>

#include "experiment/robot.hpp"
#include "sim/world/world.hpp"

namespace wmaze::app {

class SimRobot final : public experiment::Robot {
 public:
  // noise_seed seeds the world's sensor-noise stream (used only when the scenario asks for noise).
  SimRobot(const world::Scenario& scenario, std::uint64_t noise_seed) : world_(scenario, noise_seed) {}

  [[nodiscard]] int perception_size() const override { return world_.perception_size(); }
  void perceive(Eigen::VectorXf& out) override {
    if (out.size() != world_.perception_size()) out.resize(world_.perception_size());
    world_.perceive(out.data());
  }
  experiment::StepOutcome act(int action) override {
    const world::StepResult r = world_.step(action);
    return {r.obstacle, r.goal};
  }
  void start_episode(const experiment::Pose& start) override {
    world_.place({start.x_m, start.y_m, start.heading_rad});
  }
  [[nodiscard]] experiment::Pose pose() const override {
    const world::Pose& p = world_.pose();
    return {p.x_m, p.y_m, p.heading_rad};
  }
  void set_goal(double x_m, double y_m) override { world_.set_platform_centre({x_m, y_m}); }
  [[nodiscard]] const world::World& world() const { return world_; }

 private:
  world::World world_;
};

}  // namespace wmaze::app
