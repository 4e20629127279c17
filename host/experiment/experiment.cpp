// Trials and the parallel experiment runner.
#include "experiment.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "experiment/episode.hpp"
#include "experiment/observer.hpp"
#include "learn/random.hpp"

namespace wmaze::experiment {

const char* to_string(Phase phase) noexcept {
  switch (phase) {
    case Phase::untrained:
      return "untrained";
    case Phase::training:
      return "training";
    case Phase::evaluation:
      return "evaluation";
  }
  return "?";
}

const char* to_string(LearnerKind kind) noexcept {
  switch (kind) {
    case LearnerKind::wmtk:
      return "wmtk";
    case LearnerKind::naive_q:
      return "naive_q";
    case LearnerKind::td_mlp:
      return "td_mlp";
    case LearnerKind::fmd_ac:
      return "fmd-ac";
    case LearnerKind::fmd_coord:
      return "fmd-coord";
    case LearnerKind::sr:
      return "sr";
  }
  return "?";
}

std::unique_ptr<learn::Learner> make_learner(const LearnerConfig& config, int states, learn::RandomStream stream) {
  if (config.kind == LearnerKind::wmtk) {
    learn::CriticParams p = config.critic;
    p.states = states;
    if (config.nonstationary.method != learn::Adaptation::none) {
      return std::make_unique<learn::NonStationaryLearner>(p, config.nonstationary, config.reward, stream);
    }
    return std::make_unique<learn::WmtkLearner>(p, config.reward, stream);
  }
  if (config.kind == LearnerKind::fmd_ac || config.kind == LearnerKind::fmd_coord) {
    learn::FmdRobotParams p = config.fmd;
    p.model.coordinates = config.kind == LearnerKind::fmd_coord;
    return std::make_unique<learn::FmdLearner>(p, config.reward, stream);
  }
  if (config.kind == LearnerKind::sr) {
    learn::SrRobotParams p = config.sr;
    p.model.states = states;
    return std::make_unique<learn::SrLearner>(p, config.reward, stream);
  }
  if (config.kind == LearnerKind::td_mlp) {
    return std::make_unique<learn::TdMlpLearner>(config.mlp, config.reward, stream);
  }
  learn::NaiveQParams p = config.naive_q;
  p.states = states;
  return std::make_unique<learn::NaiveQLearner>(p, config.reward, stream);
}

namespace {

learn::RandomStream stream_for(const ExperimentConfig& config, int trial, learn::Stream which) {
  const std::uint64_t seed = learn::split_seed(config.seed, static_cast<std::uint64_t>(trial), which);
  return config.learner.rng == RngMode::glibc ? learn::RandomStream::glibc(static_cast<std::uint32_t>(seed))
                                              : learn::RandomStream::mt(seed);
}

std::mt19937_64 engine_for(const ExperimentConfig& config, int trial, learn::Stream which) {
  return std::mt19937_64(learn::split_seed(config.seed, static_cast<std::uint64_t>(trial), which));
}

// Where the goal schedule stands: moves applied so far, for the EpisodeRecord and the recorded paths.
struct GoalState {
  const std::vector<GoalMove>* schedule = nullptr;
  std::size_t next = 0;
  int segment = 0;  // moves after episode 0 applied so far
  double x_m = std::numeric_limits<double>::quiet_NaN();
  double y_m = std::numeric_limits<double>::quiet_NaN();

  // Applies every move due at or before `episode`.
  void advance(int episode, Robot& robot) {
    while (schedule != nullptr && next < schedule->size() && (*schedule)[next].episode <= episode) {
      const GoalMove& m = (*schedule)[next++];
      robot.set_goal(m.x_m, m.y_m);
      x_m = m.x_m;
      y_m = m.y_m;
      segment += m.episode > 0 ? 1 : 0;
    }
  }
};

struct PhaseRun {
  Phase phase;
  int trial;
  int max_moves;
  const std::vector<PathRequest>* paths;
  int redos;                  // how often a faulty episode may be run again
  const EpisodeCheck* check;  // may be empty
};

bool wants_path(const PhaseRun& run, std::size_t e) {
  bool record = false;
  for (const PathRequest& p : *run.paths) {
    record = record || (p.trial == run.trial && p.phase == static_cast<int>(run.phase) && p.episode == static_cast<int>(e));
  }
  return record;
}

// Runs one episode, again (from the learner as it was before it) while the check or the robot finds it faulty, at
// most run.redos times; each redo is noted in out.redos. Throws EpisodeFault when the redos are used up.
EpisodeOutcome run_checked(const PhaseRun& run, const EpisodeStart& start, std::size_t e, Robot& robot,
                           const StateFunction& state_of, std::unique_ptr<learn::Learner>& learner,
                           Eigen::VectorXf& perception, EpisodeRecord& r, std::vector<Pose>* path, TrialResult& out) {
  // The learner before the episode, to go back to when the episode turns out faulty.
  const std::unique_ptr<learn::Learner> snapshot = run.redos > 0 ? learner->clone() : nullptr;
  for (int attempt = 0;; ++attempt) {
    if (path != nullptr) path->clear();
    std::string fault;
    EpisodeOutcome o;
    try {
      o = run_episode(robot, state_of, *learner, start.pose, run.max_moves, perception, path);
      r.moves = o.moves;
      r.found = o.found;
      if (run.check != nullptr && *run.check) fault = (*run.check)(r);
    } catch (const EpisodeFault& f) {
      fault = f.what();
    }
    if (fault.empty()) return o;
    const std::string where = std::string(to_string(run.phase)) + " episode " + std::to_string(e) + " of trial " +
                              std::to_string(run.trial) + ": ";
    if (attempt >= run.redos) {
      throw EpisodeFault(where + fault +
                         (run.redos > 0 ? " (after " + std::to_string(run.redos) + " redos)" : std::string()));
    }
    out.redos.push_back({run.trial, run.phase, static_cast<int>(e), fault});
    learner = snapshot->clone();
  }
}

RecordedPath recorded_path(const PhaseRun& run, const EpisodeRecord& r, const GoalState* goals, std::vector<Pose> poses) {
  RecordedPath rp;
  rp.trial = run.trial;
  rp.phase = run.phase;
  rp.episode = r.episode;
  if (goals != nullptr) {
    rp.goal_x_m = goals->x_m;
    rp.goal_y_m = goals->y_m;
  } else {
    rp.goal_x_m = rp.goal_y_m = std::numeric_limits<double>::quiet_NaN();
  }
  rp.moves = r.moves;
  rp.found = r.found;
  rp.poses = std::move(poses);
  return rp;
}

void run_phase(const PhaseRun& run, const std::vector<EpisodeStart>& starts, Robot& robot,
               const StateFunction& state_of, std::unique_ptr<learn::Learner>& learner, Eigen::VectorXf& perception,
               GoalState* goals, TrialResult& out, const std::function<void()>& on_episode) {
  const Phase phase = run.phase;
  learner->set_learning(phase == Phase::training);
  std::vector<Pose> path;
  for (std::size_t e = 0; e < starts.size(); ++e) {
    if (goals != nullptr) {
      goals->advance(static_cast<int>(e), robot);
    }
    const bool record = wants_path(run, e);
    EpisodeRecord r;
    r.trial = run.trial;
    r.phase = phase;
    r.episode = static_cast<int>(e);
    r.start_index = starts[e].index;
    r.start = starts[e].pose;
    r.goal_segment = goals != nullptr ? goals->segment : 0;
    EpisodeObserver* const observer = episode_observer();
    if (observer != nullptr) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      observer->begin_episode({run.trial, phase, r.episode, r.start_index, r.start,
                               goals != nullptr ? goals->x_m : nan, goals != nullptr ? goals->y_m : nan});
    }
    const EpisodeOutcome o =
        run_checked(run, starts[e], e, robot, state_of, learner, perception, r, record ? &path : nullptr, out);
    r.moves = o.moves;
    r.found = o.found;
    r.total_reward = o.total_reward;
    r.obstacles = o.obstacles;
    r.empty_choices = o.empty_choices;
    out.episodes.push_back(r);
    if (observer != nullptr) {
      observer->end_episode(r);
    }
    if (record) out.paths.push_back(recorded_path(run, r, goals, path));
    if (on_episode) {
      on_episode();
    }
  }
  if (phase == Phase::training) {
    // The last training episode's final reward, absorbed explicitly (the environment as at an episode start).
    learn::StepContext reset;
    reset.max_moves = run.max_moves;
    learner->absorb_final(reset);
  }
}

}  // namespace

std::vector<EpisodeRecord> run_trial(const ExperimentConfig& config, int trial, Robot& robot,
                                     const StateFunction& state_of, const std::function<void()>& on_episode) {
  return run_trial_with_paths(config, trial, robot, state_of, on_episode).episodes;
}

TrialResult run_trial_with_paths(const ExperimentConfig& config, int trial, Robot& robot,
                                 const StateFunction& state_of, const std::function<void()>& on_episode,
                                 const EpisodeCheck& check) {
  TrialResult out;
  run_trial_into(config, trial, robot, state_of, on_episode, check, out);
  return out;
}

void run_trial_into(const ExperimentConfig& config, int trial, Robot& robot, const StateFunction& state_of,
                    const std::function<void()>& on_episode, const EpisodeCheck& check, TrialResult& out) {
  if (config.max_moves < 1 || config.training_episodes < 0 || config.evaluation_episodes < 0) {
    throw std::invalid_argument("experiment: max_moves >= 1 and non-negative episode counts required");
  }
  if (robot.perception_size() != state_of.som().dim()) {
    throw std::invalid_argument("experiment: the robot's perceptual vector has " +
                                std::to_string(robot.perception_size()) + " entries but the SOM expects " +
                                std::to_string(state_of.som().dim()));
  }
  for (std::size_t i = 1; i < config.goal_schedule.size(); ++i) {
    if (config.goal_schedule[i].episode < config.goal_schedule[i - 1].episode) {
      throw std::invalid_argument("experiment: the goal schedule must be sorted by episode");
    }
  }
  // Initial weights from the weights stream; in glibc mode that stream continues into the trial (WMtk's order).
  std::unique_ptr<learn::Learner> learner =
      make_learner(config.learner, state_of.states(), stream_for(config, trial, learn::Stream::weights));
  std::unique_ptr<learn::Learner> untrained;
  if (config.untrained_level) {
    untrained = learner->clone_with_stream(stream_for(config, trial, learn::Stream::untrained_eval));
  }
  if (config.learner.rng == RngMode::project) {
    learner = learner->clone_with_stream(stream_for(config, trial, learn::Stream::exploration));
  }
  auto schedule_rng = engine_for(config, trial, learn::Stream::start_schedule);
  auto noise_rng = engine_for(config, trial, learn::Stream::start_noise);
  const auto training =
      make_starts(config.training_starts, config.training_episodes, config.bounds, schedule_rng, noise_rng);
  const auto evaluation =
      make_starts(config.evaluation_starts, config.evaluation_episodes, config.bounds, schedule_rng, noise_rng);

  GoalState goals;
  GoalState* goals_ptr = nullptr;
  if (!config.goal_schedule.empty()) {
    goals.schedule = &config.goal_schedule;
    goals.advance(0, robot);  // the first goal holds for the untrained level too
    goals_ptr = &goals;
  }
  Eigen::VectorXf perception(robot.perception_size());
  out.episodes.reserve(training.size() + 2 * evaluation.size());
  const int redos = std::max(config.episode_redos, 0);
  if (untrained) {
    GoalState fixed = goals;  // the untrained level sees the first goal only
    fixed.schedule = nullptr;
    run_phase({Phase::untrained, trial, config.max_moves, &config.record_paths, redos, &check}, evaluation, robot,
              state_of, untrained, perception, goals_ptr != nullptr ? &fixed : nullptr, out, on_episode);
  }
  run_phase({Phase::training, trial, config.max_moves, &config.record_paths, redos, &check}, training, robot,
            state_of, learner, perception, goals_ptr, out, on_episode);
  GoalState last = goals;  // evaluation keeps the last goal
  last.schedule = nullptr;
  run_phase({Phase::evaluation, trial, config.max_moves, &config.record_paths, redos, &check}, evaluation, robot,
            state_of, learner, perception, goals_ptr != nullptr ? &last : nullptr, out, on_episode);
}

ExperimentResult run_experiment(const ExperimentConfig& config, const RobotFactory& make_robot,
                                const StateFunction& state_of, const ProgressFn& progress, const EpisodeCheck& check,
                                ExperimentResult* finished) {
  if (config.trials < 1) {
    throw std::invalid_argument("experiment: trials must be >= 1");
  }
  const int hw = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  const int threads = std::clamp(config.threads > 0 ? config.threads : hw, 1, config.trials);
  std::vector<TrialResult> per_trial(static_cast<std::size_t>(config.trials));

  std::mutex progress_mutex;
  Progress state;
  state.trials_total = config.trials;
  state.episodes_total =
      static_cast<std::int64_t>(config.trials) *
      (config.training_episodes + config.evaluation_episodes * (config.untrained_level ? 2 : 1));
  const auto on_episode = [&] {
    if (!progress) {
      return;
    }
    const std::scoped_lock lock(progress_mutex);
    ++state.episodes_done;
    progress(state);
  };

  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto worker = [&] {
    for (int t = next++; t < config.trials && !failed; t = next++) {
      try {
        const std::unique_ptr<Robot> robot = make_robot(t);
        if (!robot) {
          throw std::runtime_error("experiment: the robot factory returned no robot for trial " + std::to_string(t));
        }
        run_trial_into(config, t, *robot, state_of, on_episode, check, per_trial[static_cast<std::size_t>(t)]);
        if (progress) {
          const std::scoped_lock lock(progress_mutex);
          ++state.trials_done;
          progress(state);
        }
      } catch (...) {
        const std::scoped_lock lock(error_mutex);
        if (!error) {
          error = std::current_exception();
        }
        failed = true;
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (int i = 1; i < threads; ++i) {
      pool.emplace_back(worker);
    }
    worker();
  }
  ExperimentResult result;
  result.trials = config.trials;
  for (auto& rows : per_trial) {
    result.episodes.insert(result.episodes.end(), rows.episodes.begin(), rows.episodes.end());
    result.redos.insert(result.redos.end(), rows.redos.begin(), rows.redos.end());
    for (auto& p : rows.paths) {
      result.paths.push_back(std::move(p));
    }
  }
  if (error) {
    if (finished != nullptr) {
      *finished = std::move(result);
    }
    std::rethrow_exception(error);
  }
  return result;
}

}  // namespace wmaze::experiment
