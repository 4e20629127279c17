// The episode loop exactly as docs/learning.md §2.5 describes it (the order the golden traces were recorded in).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "experiment/robot.hpp"
#include "experiment/state_function.hpp"
#include "learn/learner.hpp"

namespace wmaze::experiment {

struct EpisodeOutcome {
  int moves = 0;             // actions executed, including the one landing on the platform; max moves if not found
  bool found = false;
  double total_reward = 0.0;  // sum of the reward function's values over this episode's ticks
  int obstacles = 0;          // moves that triggered the avoidance behaviour
  int empty_choices = 0;      // moves whose action was the random fallback for an empty store
};

// Reset n and the flags; start the episode (absorbs the previous final reward); repeat { tick; stop if the goal
// was found or n >= max moves (that was the extra final tick); execute the held action or a random fallback;
// n += 1; flags from the move }. `perception` is scratch space of robot.perception_size(). The learner observes
// the raw perception before every new_episode and tick. With `path`, the pose after the start and after every
// move is appended to it.
EpisodeOutcome run_episode(Robot& robot, const StateFunction& state_of, learn::Learner& learner, const Pose& start,
                           int max_moves, Eigen::VectorXf& perception, std::vector<Pose>* path = nullptr);

}  // namespace wmaze::experiment
