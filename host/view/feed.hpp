// The host's side of the live view: an EpisodeObserver that fills a view::Store (tools/view) from the episode
// loop: the latest state of one trial (the one shown) and every finished episode. The run never waits for the
// server: the sample is published at most ~30 times a second and only when its lock is free (a frame skipped
// otherwise), and nothing here does I/O. Pause, single step, speed and "move the platform now" come the other
// way, through the store's controls, read at each decision.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "experiment/observer.hpp"
#include "view/store.hpp"

namespace wmaze::view {

class LiveFeed final : public experiment::EpisodeObserver, public Store {
 public:
  // episodes_per_trial: how many episodes one trial has (the trial shown changes when it has had them all);
  // platform: where the robot's own platform is (shown until a schedule or the page moves it).
  LiveFeed(int episodes_per_trial, double platform_x_m, double platform_y_m, int nodes);

  void begin_episode(const experiment::EpisodeContext& context) override;
  void decision(experiment::Robot& robot, const learn::Learner& learner, const Eigen::VectorXf& perception,
                int state, int node, int action) override;
  void end_episode(const experiment::EpisodeRecord& record) override;

  // A new stage of a many-stage run (reproduce: one experiment after another), between two runs of trials: forgets
  // the episodes and trails of the last one. Not while a run is under way.
  void restart(int episodes_per_trial, double platform_x_m, double platform_y_m, int nodes);

 private:
  void publish(experiment::Robot& robot, const learn::Learner& learner, const Eigen::VectorXf& perception, int state,
               int node, int action);

  // Changed only by restart, between runs.
  int episodes_per_trial_;
  int nodes_;
  // Which trial (of which cell) is shown; changed in begin_episode under follow_mutex_ when the shown one is done.
  std::mutex follow_mutex_;
  std::pair<int, int> followed_{-1, -1};  // (cell, trial); trial -1: none yet
  std::map<std::pair<int, int>, int> episodes_of_trial_;  // under follow_mutex_

  // State of the trial shown, touched only by the thread running it.
  experiment::EpisodeContext context_{};  // its trial: as the view counts it (unit_of)
  int cell_ = 0;
  int step_ = 0;
  std::vector<TrailPoint> trail_;
  std::chrono::steady_clock::time_point last_publish_{};
  // What the learner looked like at the last decision, to see events (touched by the thread shown only).
  const learn::Learner* watched_learner_ = nullptr;
  double last_forgetting_ = 0.0;
  int last_resets_ = 0;
  int last_alarms_ = 0;
  void note_learner(const learn::Learner& learner);
  std::chrono::steady_clock::time_point last_frames_{};
  void add_learner_event(const std::string& kind, const std::string& text);
  std::chrono::steady_clock::time_point next_move_{};
  double platform_x_m_;
  double platform_y_m_;
};

}  // namespace wmaze::view
