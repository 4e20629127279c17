// bench_loop: the whole in-process loop (perception + SOM + WMtk critic + kinematics) in steps/s on one core.
#include <benchmark/benchmark.h>

#include <random>

#include "experiment/episode.hpp"
#include "experiment/experiment.hpp"
#include "learn/random.hpp"
#include "learn/som.hpp"
#include "learn/wmtk_critic.hpp"
#include "sim/world/world.hpp"
#include "sim_robot.hpp"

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

}  // namespace

BENCHMARK_MAIN();
