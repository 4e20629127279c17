// The state function: perceptual vector -> SOM best-matching node, optionally x the place cell of the pose.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "experiment/robot.hpp"
#include "learn/place_cells.hpp"
#include "learn/som.hpp"

namespace wmaze::experiment {

// Read-only and shared by all trials (the SOM is trained once per scenario and seed).
class StateFunction {
 public:
  explicit StateFunction(const learn::Som& som) : som_(&som) {}
  StateFunction(const learn::Som& som, const learn::PlaceCells& cells) : som_(&som), cells_(cells) {}

  // Number of states the learner sees: SOM nodes, times place cells if used.
  [[nodiscard]] int states() const noexcept { return som_->nodes() * (cells_ ? cells_->count() : 1); }
  [[nodiscard]] bool uses_place_cells() const noexcept { return cells_.has_value(); }
  [[nodiscard]] const learn::Som& som() const noexcept { return *som_; }

  // `last_node` (optional, in and out): the node of the previous call, a hint that makes the search faster and
  // never changes its result; replaced by this call's node.
  [[nodiscard]] int operator()(const Eigen::VectorXf& perception, const Robot& robot, int* last_node = nullptr) const {
    const int node = som_->bmu(perception, last_node != nullptr ? *last_node : -1);
    if (last_node != nullptr) {
      *last_node = node;
    }
    if (!cells_) {
      return node;
    }
    const Pose p = robot.pose();
    return cells_->combined_state(node, cells_->cell(p.x_m, p.y_m));
  }

 private:
  const learn::Som* som_;
  std::optional<learn::PlaceCells> cells_;
};

}  // namespace wmaze::experiment
