// bench_loop: the whole in-process loop (perception + SOM + WMtk critic + kinematics) in steps/s on one core; the
// same loop with the other models (FMD actor-critic, with coordinates, SR over SOM nodes and over place cells), and
// the FMD model in its own pool.
#include <benchmark/benchmark.h>

#include <random>

#include "experiment/episode.hpp"
#include "experiment/experiment.hpp"
#include "experiment/pool.hpp"
#include "learn/fmd_learner.hpp"
#include "learn/random.hpp"
#include "learn/som.hpp"
#include "learn/wmtk_critic.hpp"
#include "sim/world/world.hpp"
#include "run/sim_robot.hpp"

namespace {

using namespace wmaze;

// A SOM over the scenario's perceptual space: initialised from (and briefly trained on) random-pose vectors.
learn::Som make_som(const world::Scenario& s, int side) {
  const auto rows = world::random_pose_vectors(s, 2000, 7);
  const int dim = s.perception_size();
  const Eigen::MatrixXf data = Eigen::Map<const Eigen::MatrixXf>(rows.data(), dim, 2000);
  learn::Som som(side, side, dim);
  std::mt19937_64 rng(8);
  som.init_from_samples(data, rng);
  learn::SomTraining t;
  t.epochs = 2;
  som.train(data, t, rng);
  return som;
}

// Training episodes from the four starts, in order, with the thesis defaults; counts every move.
void loop(benchmark::State& state) {
  const world::Scenario s = world::load_scenario(WMAZE_SOURCE_DIR "/scenarios/sim.toml");
  const int side = static_cast<int>(state.range(0));
  const learn::Som som = make_som(s, side);
  const experiment::StateFunction state_of(som);
  app::SimRobot robot(s, 1);
  learn::CriticParams p;
  p.states = som.nodes();
  learn::WmtkLearner learner(p, learn::RewardFunction{}, learn::RandomStream::mt(5));
  Eigen::VectorXf perception(robot.perception_size());
  std::int64_t steps = 0;
  std::size_t start = 0;
  for (auto _ : state) {
    const world::Pose& st = s.starts[start++ % s.starts.size()];
    const auto o = experiment::run_episode(robot, state_of, learner, {st.x_m, st.y_m, st.heading_rad}, s.max_moves,
                                           perception);
    steps += o.moves;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["moves_per_episode"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
}
BENCHMARK(loop)->Arg(4)->Arg(8)->Arg(12)->Arg(20)->Arg(32)->Unit(benchmark::kMicrosecond);

// The loop's parts on their own, over the poses and perceptions of 400 recorded training episodes (as `loop`): 0 the
// perception at each pose, 1 the BMU of each perception (with the previous node as the hint, as the loop passes it).
void loop_part(benchmark::State& state) {
  const world::Scenario s = world::load_scenario(WMAZE_SOURCE_DIR "/scenarios/sim.toml");
  const int side = static_cast<int>(state.range(1));
  const learn::Som som = make_som(s, side);
  const experiment::StateFunction state_of(som);
  app::SimRobot robot(s, 1);
  learn::CriticParams p;
  p.states = som.nodes();
  learn::WmtkLearner learner(p, learn::RewardFunction{}, learn::RandomStream::mt(5));
  Eigen::VectorXf perception(robot.perception_size());
  std::vector<experiment::Pose> poses;
  for (std::size_t e = 0; e < 400; ++e) {
    const world::Pose& st = s.starts[e % s.starts.size()];
    (void)experiment::run_episode(robot, state_of, learner, {st.x_m, st.y_m, st.heading_rad}, s.max_moves,
                                  perception, &poses);
  }
  const int dim = s.perception_size();
  std::vector<float> inputs(poses.size() * static_cast<std::size_t>(dim));
  world::World w(s, 1);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    w.place({poses[i].x_m, poses[i].y_m, poses[i].heading_rad});
    w.perceive(inputs.data() + i * static_cast<std::size_t>(dim));
  }
  const bool perceive = state.range(0) == 0;
  std::size_t i = 0;
  int node = -1;
  for (auto _ : state) {
    if (perceive) {
      w.place({poses[i].x_m, poses[i].y_m, poses[i].heading_rad});
      w.perceive(inputs.data() + i * static_cast<std::size_t>(dim));
    } else {
      node = som.bmu(inputs.data() + i * static_cast<std::size_t>(dim), node);
      benchmark::DoNotOptimize(node);
    }
    i = i + 1 == poses.size() ? 0 : i + 1;
  }
  state.SetLabel(perceive ? "perceive" : "bmu");
  state.counters["per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(loop_part)->Args({0, 8})->Args({1, 8})->Args({1, 20})->Unit(benchmark::kNanosecond);

// The models of docs/models.md in the same loop, 8 x 8 SOM, with run_options' defaults: 0 fmd-ac, 1 fmd-coord,
// 2 sr over SOM nodes, 3 sr over 16 x 20 place cells.
void loop_models(benchmark::State& state) {
  const world::Scenario s = world::load_scenario(WMAZE_SOURCE_DIR "/scenarios/sim.toml");
  const learn::Som som = make_som(s, 8);
  const experiment::StateFunction state_of(som);
  app::SimRobot robot(s, 1);
  const world::Vec2 lo = s.min_corner();
  const world::Vec2 hi = s.max_corner();
  std::vector<double> turns;
  for (const auto& a : s.actions) turns.push_back(a.turn_rate_rps * s.step_s);
  std::unique_ptr<learn::Learner> learner;
  const int kind = static_cast<int>(state.range(0));
  if (kind <= 1) {
    learn::FmdRobotParams p;
    p.field = {lo.x, hi.x, lo.y, hi.y, 0.25, 0.5};
    p.action_turns_rad = turns;
    p.model.gamma = 0.99;
    p.model.coordinates = kind == 1;
    learner = std::make_unique<learn::FmdLearner>(p, learn::RewardFunction{}, learn::RandomStream::mt(5));
    state.SetLabel(kind == 1 ? "fmd-coord" : "fmd-ac");
  } else {
    learn::SrRobotParams p;
    p.model.states = som.nodes();
    p.model.gamma = 0.99;
    p.place_cells = kind == 3;
    p.cells_x = 16;
    p.cells_y = 20;
    p.bounds = {lo.x, hi.x, lo.y, hi.y};
    p.action_turns_rad = turns;
    learner = std::make_unique<learn::SrLearner>(p, learn::RewardFunction{}, learn::RandomStream::mt(5));
    state.SetLabel(kind == 3 ? "sr (place cells)" : "sr (SOM)");
  }
  Eigen::VectorXf perception(robot.perception_size());
  std::int64_t steps = 0;
  std::size_t start = 0;
  for (auto _ : state) {
    const world::Pose& st = s.starts[start++ % s.starts.size()];
    const auto o = experiment::run_episode(robot, state_of, *learner, {st.x_m, st.y_m, st.heading_rad}, s.max_moves,
                                           perception);
    steps += o.moves;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["moves_per_episode"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
}
BENCHMARK(loop_models)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

// FMD in its own pool (scenarios/fmd_pool.toml): one rat's DMP task (9 days x 4 trials), one thread.
void pool_dmp(benchmark::State& state) {
  experiment::PoolConfig c;
  c.scenario = experiment::load_pool_scenario(WMAZE_SOURCE_DIR "/scenarios/fmd_pool.toml");
  c.model.coordinates = state.range(0) == 1;
  c.rats = 1;
  c.threads = 1;
  std::int64_t steps = 0;
  for (auto _ : state) {
    steps += experiment::run_pool(c).steps;
    ++c.seed;
  }
  state.SetLabel(c.model.coordinates ? "fmd-coord" : "fmd-ac");
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(pool_dmp)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
