// LiveFeed: the store filled from the episode loop (the trial shown, the finished episodes, the learner's events).
#include "feed.hpp"

#include <cmath>
#include <cstdio>
#include <thread>

#include "camera_frames.hpp"
#include "learn/fmd_learner.hpp"
#include "learn/naive_q.hpp"
#include "learn/nonstationary.hpp"
#include "learn/wmtk_critic.hpp"

namespace wmaze::view {

namespace {

// Whether the calling thread runs the trial shown (set in begin_episode). One feed exists per process.
thread_local bool this_thread_followed = false;

constexpr auto kPublishPeriod = std::chrono::milliseconds(33);  // ~30 samples a second at most
constexpr auto kFramePeriod = std::chrono::milliseconds(500);

// The greedy action and its value per state, for the learners with a table or a critic over the SOM's states to
// ask (WMtk, naive Q, SR over SOM nodes; the place-cell learners have no per-node values).
const learn::WmtkCritic* critic_of(const learn::Learner& learner) {
  if (const auto* w = dynamic_cast<const learn::WmtkLearner*>(&learner)) return &w->critic();
  if (const auto* n = dynamic_cast<const learn::NonStationaryLearner*>(&learner)) return &n->critic();
  return nullptr;
}

void read_values(const learn::Learner& learner, int states, std::vector<int>& greedy, std::vector<float>& value) {
  const learn::WmtkCritic* critic = critic_of(learner);
  const auto* q = dynamic_cast<const learn::NaiveQLearner*>(&learner);
  const auto* sr = dynamic_cast<const learn::SrLearner*>(&learner);
  if (sr != nullptr && sr->over_place_cells()) sr = nullptr;
  greedy.clear();
  value.clear();
  if (critic == nullptr && q == nullptr && sr == nullptr) return;
  const int actions = critic != nullptr ? critic->params().chunks : sr != nullptr ? sr->table().params().actions : 5;
  greedy.resize(static_cast<std::size_t>(states));
  value.resize(static_cast<std::size_t>(states));
  for (int s = 0; s < states; ++s) {
    int best = 0;
    double best_value = -INFINITY;
    for (int a = 0; a < actions; ++a) {
      const double v = critic != nullptr ? critic->value(s, a) : sr != nullptr ? sr->table().q(s, a) : q->q(s, a);
      if (v > best_value) {
        best_value = v;
        best = a;
      }
    }
    greedy[static_cast<std::size_t>(s)] = best;
    value[static_cast<std::size_t>(s)] = static_cast<float>(best_value);
  }
}

}  // namespace

LiveFeed::LiveFeed(int episodes_per_trial, double platform_x_m, double platform_y_m, int nodes)
    : Store(platform_x_m, platform_y_m),
      episodes_per_trial_(episodes_per_trial),
      nodes_(nodes),
      platform_x_m_(platform_x_m),
      platform_y_m_(platform_y_m) {}

namespace {
// The trial of the calling thread as the view counts it: (cell, trial) of the unit the trial engine set, else the
// experiment's own trial number.
std::pair<int, int> unit_of(int trial) {
  const experiment::ObservedUnit u = experiment::observed_unit();
  return u.trial >= 0 ? std::pair{std::max(u.cell, 0), u.trial} : std::pair{0, trial};
}
}  // namespace

void LiveFeed::begin_episode(const experiment::EpisodeContext& context) {
  const std::pair<int, int> unit = unit_of(context.trial);
  {
    const std::scoped_lock lock(follow_mutex_);
    const auto done = [this](const std::pair<int, int>& u) {
      const auto it = episodes_of_trial_.find(u);
      return it != episodes_of_trial_.end() && it->second >= episodes_per_trial_;
    };
    if (followed_.second < 0 || done(followed_)) followed_ = unit;
    this_thread_followed = unit == followed_;
  }
  if (!this_thread_followed) return;
  if (unit != std::pair{cell_, context_.trial}) watched_learner_ = nullptr;  // another trial: another learner
  context_ = context;
  context_.trial = unit.second;
  cell_ = unit.first;
  if (!std::isnan(context.goal_x_m)) {
    platform_x_m_ = context.goal_x_m;
    platform_y_m_ = context.goal_y_m;
  }
  step_ = 0;
  trail_.clear();
}

void LiveFeed::decision(experiment::Robot& robot, const learn::Learner& learner, const Eigen::VectorXf& perception,
                        int state, int node, int action) {
  const bool followed = this_thread_followed;
  wait_while_paused(followed);
  if (!followed) return;
  const bool watched = this->watched();
  const double speed = this->speed();
  auto now = watched || speed > 0.0 ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  if (speed > 0.0) {
    if (next_move_ > now) {
      std::this_thread::sleep_until(next_move_);
      now = std::chrono::steady_clock::now();
    }
    next_move_ = std::max(next_move_, now - std::chrono::seconds(1)) +
                 std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / speed));
  }
  double x = 0.0;
  double y = 0.0;
  if (take_platform_request(x, y)) {
    std::string notice;
    try {
      robot.set_goal(x, y);
      platform_x_m_ = x;
      platform_y_m_ = y;
      notice = "platform moved from the view; this run no longer follows from its seed alone";
    } catch (const std::exception& e) {
      notice = std::string("platform not moved: ") + e.what();
    }
    set_notice(std::move(notice));
  }
  ++step_;
  if (!watched) return;  // nobody looks: a page that connects later sees the next decisions and every episode
  note_learner(learner);
  // Camera images are large: twice a second, drawn here (the robot's pipeline is this thread's), copied by the
  // server, which encodes them.
  if (now - last_frames_ >= kFramePeriod) {
    if (const auto* cameras = dynamic_cast<const CameraFrames*>(&robot)) {
      last_frames_ = now;
      offer_frames(cameras->annotated_frames());
    }
  }
  const experiment::Pose p = robot.pose();
  trail_.push_back({static_cast<float>(p.x_m), static_cast<float>(p.y_m)});
  // ~30 samples a second; every decision when the run is slowed down or single-stepped.
  if (speed > 0.0 || paused() || now - last_publish_ >= kPublishPeriod) {
    publish(robot, learner, perception, state, node, action);
    last_publish_ = now;
  }
}

void LiveFeed::publish(experiment::Robot& robot, const learn::Learner& learner, const Eigen::VectorXf& perception,
                       int state, int node, int action) {
  // The server is copying: this frame is skipped, the run goes on.
  try_publish([&](LiveSample& s) {
    s.cell = cell_;
    s.trial = context_.trial;
    s.phase = static_cast<int>(context_.phase);
    s.episode = context_.episode;
    s.step = step_;
    const experiment::Pose p = robot.pose();
    s.pose = {p.x_m, p.y_m, p.heading_rad};
    s.trail = trail_;
    s.perception.assign(perception.data(), perception.data() + perception.size());
    s.node = node;
    s.state = state;
    s.action = action;
    s.platform_x_m = platform_x_m_;
    s.platform_y_m = platform_y_m_;
    read_values(learner, nodes_, s.greedy, s.value);
    const learn::WmtkCritic* critic = critic_of(learner);
    s.trace_length = critic != nullptr ? static_cast<int>(critic->trace_length()) : -1;
    s.td_error = critic != nullptr ? critic->td_error() : NAN;
    const auto* ns = dynamic_cast<const learn::NonStationaryLearner*>(&learner);
    s.forgetting = ns != nullptr ? ns->forgetting_factor() : NAN;
  });
}

void LiveFeed::add_learner_event(const std::string& kind, const std::string& text) {
  add_event({0, context_.trial, static_cast<int>(context_.phase), context_.episode, step_, kind, text});
}

// Called at every decision of the trial shown while a client looks: compares the learner with the last decision.
void LiveFeed::note_learner(const learn::Learner& learner) {
  const auto* ns = dynamic_cast<const learn::NonStationaryLearner*>(&learner);
  if (&learner != watched_learner_) {  // another trial's learner (or a redone episode's copy): a new baseline
    watched_learner_ = &learner;
    last_forgetting_ = ns != nullptr ? ns->forgetting_factor() : 0.0;
    last_resets_ = ns != nullptr ? ns->resets() : 0;
    last_alarms_ = ns != nullptr ? ns->alarms() : 0;
    return;
  }
  char text[160];
  if (ns == nullptr) return;
  // f_p is worked out once an episode; its value is in every sample, its switching on and off are events.
  const double f = ns->forgetting_factor();
  if ((f > 0.0) != (last_forgetting_ > 0.0)) {
    if (f > 0.0) {
      std::snprintf(text, sizeof text, "forgetting on: f_p = %.4f (short-term reward below the long-term one)", f);
    } else {
      std::snprintf(text, sizeof text, "forgetting off (f_p was %.4f)", last_forgetting_);
    }
    add_learner_event("forgetting", text);
  }
  last_forgetting_ = f;
  if (ns->resets() != last_resets_) {
    add_learner_event("reset", "weights reset to the trial's initial ones (short-term reward fell below the long-term)");
    last_resets_ = ns->resets();
  }
  if (ns->alarms() != last_alarms_) {
    std::snprintf(text, sizeof text, "change-point alarm (CUSUM %.1f): every weight decayed towards mu once", ns->cusum());
    add_learner_event("alarm", text);
    last_alarms_ = ns->alarms();
  }
}

void LiveFeed::end_episode(const experiment::EpisodeRecord& record) {
  const std::pair<int, int> unit = unit_of(record.trial);
  // The trail first: once the count below says the trial shown is done, another thread may take over trail_.
  if (this_thread_followed) add_recent_trail(trail_);
  add_episode({unit.first, unit.second, static_cast<int>(record.phase), record.episode, record.start_index,
               record.moves, record.found, record.goal_segment});
  const std::scoped_lock lock(follow_mutex_);
  const int n = ++episodes_of_trial_[unit];
  if (unit == followed_ && n >= episodes_per_trial_) {
    this_thread_followed = false;  // this thread touches the shown trial's state no more
  }
}

void LiveFeed::restart(int episodes_per_trial, double platform_x_m, double platform_y_m, int nodes) {
  {
    const std::scoped_lock lock(follow_mutex_);
    episodes_per_trial_ = episodes_per_trial;
    nodes_ = nodes;
    followed_ = {-1, -1};
    episodes_of_trial_.clear();
  }
  platform_x_m_ = platform_x_m;
  platform_y_m_ = platform_y_m;
  last_publish_ = {};
  reset(platform_x_m, platform_y_m);
  watched_learner_ = nullptr;
  last_frames_ = {};
}

}  // namespace wmaze::view
