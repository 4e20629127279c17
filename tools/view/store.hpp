// What a live view shows, kept for the server thread to copy out: the latest sample, every finished episode, the
// recent trails, the learner's events, camera images, link counters, and the controls that come the other way.
// Filled by whoever runs (the host's episode loop through host/view's LiveFeed, wmaze-sim's loop); it never
// waits for the server: the sample, the images and the links are written only when their lock is free (skipped
// otherwise), and nothing here does I/O. Plain data only: no experiment, learner or world type.
#pragma once

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace wmaze::view {

// Arena frame, metres and radians.
struct Pose {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
};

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

// The latest state of the trial shown (or of the simulator), as the server copies it.
struct LiveSample {
  std::uint64_t version = 0;  // 0: nothing published yet
  std::int64_t published_unix_ms = 0;  // wall clock when it was published (for the latency on the page)
  int cell = 0;
  int trial = -1;
  int phase = 1;
  int episode = 0;
  int step = 0;  // decisions so far in this episode
  Pose pose{};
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
  std::int64_t clock_ms = -1;  // the simulator's virtual time (wmaze-sim); -1 for a run of the host
};

// Link counters of a run over emulated or real links (SIL), set by whoever drives or serves the links.
struct LinkCounters {
  std::int64_t frames = 0;          // both links
  std::int64_t pioneer_frames = 0;  // host: SIPs and other server packets; wmaze-sim: the client's frames
  std::int64_t ir_frames = 0;
  std::int64_t rejected = 0;        // bytes the decoders threw away, both links
  std::int64_t reconnects = 0;
  std::vector<float> sonar_m;  // latest range of each sonar disc (infinity: no echo yet), when reported
  int ir = -1;                 // IR detector level: -1 unknown, 0 nothing under the robot, 1 platform
  std::int64_t ir_events = 0;  // platform detections the board reported
};

class Store {
 public:
  Store(double platform_x_m, double platform_y_m);
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  // The publisher's side (the thread that runs).
  // Whether any client is connected: with none, publishing is wasted work.
  [[nodiscard]] bool watched() const { return viewers_.load(std::memory_order_relaxed) > 0; }
  // Writes the sample when its lock is free (fill(sample) under it; version and time stamp set here); false when
  // the server was copying and this one is skipped.
  template <class Fill>
  bool try_publish(Fill&& fill) {
    std::unique_lock lock(sample_mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return false;
    sample_.version = next_version_++;
    sample_.published_unix_ms = unix_ms();
    fill(sample_);
    return true;
  }
  void add_episode(const EpisodeRow& row);
  // A finished trail (the last kRecentTrails are kept); waits for the lock (once an episode).
  void add_recent_trail(std::vector<TrailPoint> trail);
  void add_event(LearnerEvent event);  // its serial is set here
  static constexpr std::size_t kKeptEvents = 50;
  static constexpr std::size_t kRecentTrails = 5;
  // New camera images (skipped when the lock is taken).
  void offer_frames(std::vector<cv::Mat> frames);
  void set_links(const LinkCounters& links);  // skipped when the lock is taken
  void set_notice(std::string notice);
  // A platform move the page asked for, once (true and where); false when none is waiting.
  bool take_platform_request(double& x_m, double& y_m);
  // Holds the caller while paused; `stepping`: a single step from the page lets it go once.
  void wait_while_paused(bool stepping);

  // The server's side (any thread).
  // Copies the latest sample when its version is newer than `seen`; false when there is nothing new.
  bool copy_sample_if_newer(std::uint64_t seen, LiveSample& out) const;
  // Episodes finished since `from` (an index into all finished episodes) are appended to `out`; returns the new
  // index.
  std::size_t copy_episodes(std::size_t from, std::vector<EpisodeRow>& out) const;
  [[nodiscard]] std::size_t episodes_done() const;
  // The trails of the last few finished episodes, newest last, and their version.
  std::uint64_t copy_recent_trails(std::uint64_t seen, std::vector<std::vector<TrailPoint>>& out) const;
  // Learner events with a serial above `after`, appended to `out` (the last kKeptEvents are kept); returns the
  // newest serial.
  std::uint64_t copy_events(std::uint64_t after, std::vector<LearnerEvent>& out) const;
  // The last camera images; false when none newer than `seen`.
  bool copy_frames_if_newer(std::uint64_t seen, std::vector<cv::Mat>& out, std::uint64_t& version) const;
  [[nodiscard]] std::optional<LinkCounters> links() const;

  // Controls (any thread).
  void pause(bool on);
  void single_step();  // while paused: let the one shown make one more decision
  void set_speed(double moves_per_s);  // 0: as fast as the run goes
  void move_platform(double x_m, double y_m);
  void mark_finished();
  // Clients connected (the server counts them).
  void add_viewer(int delta) { viewers_.fetch_add(delta, std::memory_order_relaxed); }
  [[nodiscard]] bool paused() const { return paused_.load(std::memory_order_relaxed); }
  [[nodiscard]] double speed() const { return speed_.load(std::memory_order_relaxed); }
  [[nodiscard]] bool finished() const { return finished_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::string last_notice() const;

 protected:
  // A new stage (reproduce): forgets the sample, episodes, trails, events and images; versions go on rising.
  void reset(double platform_x_m, double platform_y_m);

 private:
  static std::int64_t unix_ms();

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

}  // namespace wmaze::view
