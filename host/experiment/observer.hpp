// A watcher of the episode loop, for the live view (host/view): process-wide, installed before a run and removed
// after it. It is called from the threads that run episodes, several at once when trials run in parallel, and
// must never throw. With none installed the loop pays one atomic load per episode and a branch per decision.
#pragma once

#include <Eigen/Core>

#include "experiment/experiment.hpp"
#include "experiment/robot.hpp"
#include "learn/learner.hpp"

namespace wmaze::experiment {

// What the experiment knows about the episode that is about to start.
struct EpisodeContext {
  int trial = 0;
  Phase phase = Phase::training;
  int episode = 0;  // within the phase
  int start_index = 0;
  Pose start{};
  double goal_x_m = 0.0;  // the goal of the schedule in force (NaN without a schedule: the robot's own platform)
  double goal_y_m = 0.0;
};

class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  // Before the robot is put at the start.
  virtual void begin_episode(const EpisodeContext& context) = 0;
  // After every decision, the final one included: the perception and state the learner ticked on, the SOM node
  // of the state, the action it chose (learn::kEmptyStore for an empty store). The robot may be told to move its
  // platform from here; the call may block (a paused view), which holds only the thread calling it.
  virtual void decision(Robot& robot, const learn::Learner& learner, const Eigen::VectorXf& perception, int state,
                        int node, int action) = 0;
  // After the episode, with its result (a redone episode ends only once, with the result that counted).
  virtual void end_episode(const EpisodeRecord& record) = 0;
};

// Which unit of a many-cell run the calling thread runs (the trial engine sets it before each trial): the cell, and
// the trial as the run numbers it (with --som-seeds the experiment's own trial number repeats across SOMs). An
// observer tells the trials apart by it; {-1, -1} (the default) when nobody set it: the experiment's trial counts.
struct ObservedUnit {
  int cell = -1;
  int trial = -1;
};
void set_observed_unit(ObservedUnit unit) noexcept;
[[nodiscard]] ObservedUnit observed_unit() noexcept;

// nullptr removes the observer. Not to be changed while a run is under way.
void set_episode_observer(EpisodeObserver* observer) noexcept;
[[nodiscard]] EpisodeObserver* episode_observer() noexcept;

}  // namespace wmaze::experiment
