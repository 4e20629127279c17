// The run's side of the live view: an EpisodeObserver that keeps the latest state of one trial (the one shown)
// and every finished episode, for the server thread to copy out. The run never waits for the server: the
// latest-value state is published at most ~30 times a second and only when its lock is free (a frame skipped
// otherwise), and nothing here does I/O. Pause, single step, speed and "move the platform now" come the other
// way, as atomics the run threads read at each decision.
#pragma once

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "experiment/observer.hpp"

namespace wmaze::view {

struct EpisodeRow {
  int cell = 0;  // of a many-cell run (reproduce); 0 otherwise
  int trial = 0;
  int phase = 1;  // experiment::Phase as int: 0 untrained, 1 training, 2 evaluation
  int episode = 0;
  int start_index = 0;
  int moves = 0;
  bool found = false;
  int goal_segment = 0;
};

struct TrailPoint {
  float x_m = 0.0F;
  float y_m = 0.0F;
};

// Something the learner of the trial shown did, when it did it: forgetting switched on or off, a reset to the
// initial weights, a change-point alarm.
struct LearnerEvent {
  std::uint64_t serial = 0;  // 1, 2, ... over the run
  int trial = 0;
  int phase = 1;
  int episode = 0;
  int step = 0;
  std::string kind;  // "forgetting", "reset", "alarm"
  std::string text;
};

// The latest state of the trial shown, as the server copies it.
struct LiveSample {
  std::uint64_t version = 0;  // 0: nothing published yet
  std::int64_t published_unix_ms = 0;  // wall clock at the decision it shows (for the latency on the page)
  int cell = 0;
  int trial = -1;
  int phase = 1;
  int episode = 0;
  int step = 0;  // decisions so far in this episode
  experiment::Pose pose{};
  std::vector<TrailPoint> trail;  // the poses of this episode so far
  std::vector<float> perception;
  int node = -1;
  int state = -1;
  int action = -1;
  std::vector<int> greedy;      // per SOM node: the greedy action (empty when the learner has no table to read)
  std::vector<float> value;     // and its value
  double platform_x_m = 0.0;
  double platform_y_m = 0.0;
  // The critic's eligibility trace and TD error, and the forgetting factor of the non-stationary learners (-1 and
  // NaN where the learner has none).
  int trace_length = -1;
  double td_error = NAN;
  double forgetting = NAN;
};

// Link counters of a run over emulated or real links (SIL), set by whoever drives the links.
struct LinkCounters {
  std::int64_t frames = 0;          // both links
  std::int64_t pioneer_frames = 0;  // SIPs and other server packets
  std::int64_t ir_frames = 0;
  std::int64_t rejected = 0;        // bytes the decoders threw away, both links
  std::int64_t reconnects = 0;
  std::vector<float> sonar_m;  // latest range of each sonar disc (infinity: no echo yet), when reported
  int ir = -1;                 // IR detector level: -1 unknown, 0 nothing under the robot, 1 platform
  std::int64_t ir_events = 0;  // platform detections the board reported
};

class LiveFeed final : public experiment::EpisodeObserver {
 public:
  // episodes_per_trial: how many episodes one trial has (the trial shown changes when it has had them all);
  // platform: where the robot's own platform is (shown until a schedule or the page moves it).
  LiveFeed(int episodes_per_trial, double platform_x_m, double platform_y_m, int nodes);

  void begin_episode(const experiment::EpisodeContext& context) override;
  void decision(experiment::Robot& robot, const learn::Learner& learner, const Eigen::VectorXf& perception,
                int state, int node, int action) override;
  void end_episode(const experiment::EpisodeRecord& record) override;

  // The server's side (any thread).
  // Copies the latest sample when its version is newer than `seen`; false when there is nothing new.
  bool copy_sample_if_newer(std::uint64_t seen, LiveSample& out) const;
  // Episodes finished since `from` (an index into all finished episodes) are appended to `out`; returns the new
  // index.
  std::size_t copy_episodes(std::size_t from, std::vector<EpisodeRow>& out) const;
  [[nodiscard]] std::size_t episodes_done() const;
  // The trails of the last few finished episodes of the trial shown, newest last, and their version.
  std::uint64_t copy_recent_trails(std::uint64_t seen, std::vector<std::vector<TrailPoint>>& out) const;
  // Learner events with a serial above `after`, appended to `out` (the last kKeptEvents are kept); returns the
  // newest serial.
  std::uint64_t copy_events(std::uint64_t after, std::vector<LearnerEvent>& out) const;
  static constexpr std::size_t kKeptEvents = 50;
  // The last camera images of the trial shown with their panels (robots that are view::CameraFrames), at most
  // twice a second; false when none newer than `seen`.
  bool copy_frames_if_newer(std::uint64_t seen, std::vector<cv::Mat>& out, std::uint64_t& version) const;
  void set_links(const LinkCounters& links);
  [[nodiscard]] std::optional<LinkCounters> links() const;

  // Controls (any thread).
  void pause(bool on);
  void single_step();  // while paused: let the trial shown make one more decision
  void set_speed(double moves_per_s);  // 0: as fast as the run goes
  void move_platform(double x_m, double y_m);
  void mark_finished();
  // A new stage of a many-stage run (reproduce: one experiment after another), between two runs of trials: forgets
  // the episodes and trails of the last one. Not while a run is under way.
  void restart(int episodes_per_trial, double platform_x_m, double platform_y_m, int nodes);
  // Clients connected (the server counts them): with none, the run publishes nothing and keeps no trail.
  void add_viewer(int delta) { viewers_.fetch_add(delta, std::memory_order_relaxed); }
  [[nodiscard]] bool paused() const { return paused_.load(std::memory_order_relaxed); }
  [[nodiscard]] double speed() const { return speed_.load(std::memory_order_relaxed); }
  [[nodiscard]] bool finished() const { return finished_.load(std::memory_order_relaxed); }
  // Called once by the run thread when a platform move from the page was applied or refused.
  [[nodiscard]] std::string last_notice() const;

 private:
  void wait_while_paused(bool followed);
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
  void add_event(const std::string& kind, const std::string& text);
  std::chrono::steady_clock::time_point next_move_{};
  double platform_x_m_;
  double platform_y_m_;

  mutable std::mutex sample_mutex_;
  LiveSample sample_;
  std::uint64_t next_version_ = 1;
  std::vector<std::vector<TrailPoint>> recent_trails_;  // under sample_mutex_
  std::uint64_t trails_version_ = 0;
  std::optional<LinkCounters> links_;
  std::vector<LearnerEvent> events_;  // under sample_mutex_
  std::vector<cv::Mat> frames_;       // under sample_mutex_
  std::uint64_t frames_version_ = 0;
  std::uint64_t event_serial_ = 0;

  mutable std::mutex episodes_mutex_;
  std::vector<EpisodeRow> episodes_;

  std::atomic<int> viewers_{0};
  std::atomic<bool> paused_{false};
  std::atomic<int> step_tokens_{0};
  std::atomic<double> speed_{0.0};
  std::atomic<bool> finished_{false};
  std::atomic<bool> platform_request_{false};
  std::atomic<double> request_x_m_{0.0};
  std::atomic<double> request_y_m_{0.0};
  std::mutex pause_mutex_;
  std::condition_variable pause_changed_;
  mutable std::mutex notice_mutex_;
  std::string notice_;
};

// Which trial's thread is the one shown: set by begin_episode for the calling thread.
}  // namespace wmaze::view
