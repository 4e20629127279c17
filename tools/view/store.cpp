// Store: the latest sample, the finished episodes, trails, events, images and links, and the controls.
#include "store.hpp"

#include <chrono>

namespace wmaze::view {

Store::Store(double platform_x_m, double platform_y_m) {
  sample_.platform_x_m = platform_x_m;
  sample_.platform_y_m = platform_y_m;
}

std::int64_t Store::unix_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void Store::add_episode(const EpisodeRow& row) {
  const std::scoped_lock lock(episodes_mutex_);
  episodes_.push_back(row);
}

void Store::add_recent_trail(std::vector<TrailPoint> trail) {
  const std::scoped_lock lock(sample_mutex_);  // once an episode: waiting here is as cheap as the copy
  recent_trails_.push_back(std::move(trail));
  if (recent_trails_.size() > kRecentTrails) recent_trails_.erase(recent_trails_.begin());
  ++trails_version_;
}

void Store::add_event(LearnerEvent event) {
  const std::scoped_lock lock(sample_mutex_);  // only when something happened: rare, waiting here is fine
  event.serial = ++event_serial_;
  events_.push_back(std::move(event));
  if (events_.size() > kKeptEvents) events_.erase(events_.begin());
}

void Store::offer_frames(std::vector<cv::Mat> frames) {
  std::unique_lock lock(sample_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  frames_ = std::move(frames);
  ++frames_version_;
}

void Store::set_links(const LinkCounters& links) {
  std::unique_lock lock(sample_mutex_, std::try_to_lock);
  if (lock.owns_lock()) links_ = links;
}

void Store::set_notice(std::string notice) {
  const std::scoped_lock lock(notice_mutex_);
  notice_ = std::move(notice);
}

bool Store::take_platform_request(double& x_m, double& y_m) {
  if (!platform_request_.load(std::memory_order_relaxed) || !platform_request_.exchange(false)) return false;
  x_m = request_x_m_.load();
  y_m = request_y_m_.load();
  return true;
}

void Store::wait_while_paused(bool stepping) {
  if (!paused_.load(std::memory_order_relaxed)) return;
  std::unique_lock lock(pause_mutex_);
  pause_changed_.wait(lock, [&] {
    if (!paused_.load()) return true;
    if (stepping && step_tokens_.load() > 0) {
      step_tokens_.fetch_sub(1);
      return true;
    }
    return false;
  });
}

bool Store::copy_sample_if_newer(std::uint64_t seen, LiveSample& out) const {
  const std::scoped_lock lock(sample_mutex_);
  if (sample_.version <= seen) return false;
  out = sample_;
  return true;
}

std::size_t Store::copy_episodes(std::size_t from, std::vector<EpisodeRow>& out) const {
  const std::scoped_lock lock(episodes_mutex_);
  for (std::size_t i = from; i < episodes_.size(); ++i) out.push_back(episodes_[i]);
  return std::max(from, episodes_.size());
}

std::size_t Store::episodes_done() const {
  const std::scoped_lock lock(episodes_mutex_);
  return episodes_.size();
}

std::uint64_t Store::copy_recent_trails(std::uint64_t seen, std::vector<std::vector<TrailPoint>>& out) const {
  const std::scoped_lock lock(sample_mutex_);
  if (trails_version_ != seen) out = recent_trails_;
  return trails_version_;
}

std::uint64_t Store::copy_events(std::uint64_t after, std::vector<LearnerEvent>& out) const {
  const std::scoped_lock lock(sample_mutex_);
  for (const LearnerEvent& e : events_) {
    if (e.serial > after) out.push_back(e);
  }
  return event_serial_;
}

bool Store::copy_frames_if_newer(std::uint64_t seen, std::vector<cv::Mat>& out, std::uint64_t& version) const {
  const std::scoped_lock lock(sample_mutex_);
  if (frames_version_ == seen) return false;
  out = frames_;  // the images are shared, not copied: the publisher never writes into them again
  version = frames_version_;
  return true;
}

std::optional<LinkCounters> Store::links() const {
  const std::scoped_lock lock(sample_mutex_);
  return links_;
}

void Store::pause(bool on) {
  {
    const std::scoped_lock lock(pause_mutex_);
    paused_ = on;
    if (!on) step_tokens_ = 0;
  }
  pause_changed_.notify_all();
}

void Store::single_step() {
  {
    const std::scoped_lock lock(pause_mutex_);
    if (!paused_) return;
    step_tokens_.fetch_add(1);
  }
  pause_changed_.notify_all();
}

void Store::set_speed(double moves_per_s) {
  speed_ = std::isfinite(moves_per_s) && moves_per_s > 0 ? moves_per_s : 0.0;
}

void Store::move_platform(double x_m, double y_m) {
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) return;
  request_x_m_ = x_m;
  request_y_m_ = y_m;
  platform_request_ = true;
}

void Store::mark_finished() {
  finished_ = true;
  pause(false);
}

std::string Store::last_notice() const {
  const std::scoped_lock lock(notice_mutex_);
  return notice_;
}

void Store::reset(double platform_x_m, double platform_y_m) {
  {
    const std::scoped_lock lock(sample_mutex_);
    sample_ = LiveSample{};  // version 0: nothing published in this stage yet (next_version_ goes on rising)
    sample_.platform_x_m = platform_x_m;
    sample_.platform_y_m = platform_y_m;
    recent_trails_.clear();
    ++trails_version_;
    events_.clear();
    frames_.clear();
    ++frames_version_;
  }
  const std::scoped_lock lock(episodes_mutex_);
  episodes_.clear();
}

}  // namespace wmaze::view
