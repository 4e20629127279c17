// One step of the simulated robot, its perception with optional noise, and SOM training data.
#include "world.hpp"

#include <cassert>
#include <cmath>

#include "avoidance.hpp"
#include "kinematics.hpp"

namespace wmaze::world {

World::World(Scenario scenario, std::uint64_t noise_seed)
    : scenario_(std::move(scenario)), finder_(scenario_), noise_(noise_seed) {
  if (!scenario_.starts.empty()) pose_ = scenario_.starts.front();
}

void World::place(const Pose& pose) {
  pose_ = pose;
  for (const Wall& w : scenario_.walls) {
    const double gap = dot(w.inward_normal, {pose_.x_m, pose_.y_m}) - w.offset_m - scenario_.robot_radius_m;
    if (gap < 0.0) {
      pose_.x_m -= gap * w.inward_normal.x;
      pose_.y_m -= gap * w.inward_normal.y;
    }
  }
}

bool World::on_platform() const {
  const double dx = pose_.x_m - scenario_.platform.centre.x;
  const double dy = pose_.y_m - scenario_.platform.centre.y;
  return dx * dx + dy * dy < scenario_.platform.radius_m * scenario_.platform.radius_m;
}

StepResult World::step(int action) {
  assert(action >= 0 && action < static_cast<int>(scenario_.actions.size()));
  const Action& a = scenario_.actions[static_cast<std::size_t>(action)];
  StepResult r;
  const double t = time_to_contact(scenario_, pose_, a.speed_mps, a.turn_rate_rps, scenario_.step_s,
                                   scenario_.robot_radius_m);
  r.collided = t < scenario_.step_s;
  if (!trig_.holds(pose_.heading_rad)) trig_.set(pose_.heading_rad);
  pose_ = arc_end(pose_, trig_, a.speed_mps, a.turn_rate_rps, t, trig_);
  r.goal = on_platform();
  if (!r.goal) r.obstacle = avoid(scenario_, pose_);
  return r;
}

void World::perceive(float* out) {
  if (!trig_.holds(pose_.heading_rad)) trig_.set(pose_.heading_rad);
  finder_.perceive(pose_, trig_.cos_h, trig_.sin_h, out);
  if (scenario_.height_noise_px <= 0.0) return;
  const int n = finder_.size();
  for (int i = 0; i < n; ++i) {
    if (out[i] == 0.0f) continue;  // noise on what is seen, never a phantom panel
    out[i] = static_cast<float>(std::max(0.0, std::nearbyint(out[i] + scenario_.height_noise_px * noise_.normal())));
  }
}

Pose random_pose(const Scenario& scenario, Rng& rng) {
  const Vec2 lo = scenario.min_corner();
  const Vec2 hi = scenario.max_corner();
  for (;;) {  // rejection sampling: uniform over the region where the body fits
    const Vec2 p{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y)};
    const double heading = rng.uniform(-std::numbers::pi, std::numbers::pi);
    if (scenario.clearance_m(p) >= scenario.robot_radius_m) return {p.x, p.y, heading};
  }
}

std::vector<float> random_pose_vectors(const Scenario& scenario, int count, std::uint64_t seed) {
  World world(scenario, seed ^ 0x9E3779B97F4A7C15ULL);
  Rng rng(seed);
  const auto n = static_cast<std::size_t>(world.perception_size());
  std::vector<float> data(static_cast<std::size_t>(count) * n);
  for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) {
    world.place(random_pose(scenario, rng));
    world.perceive(data.data() + i * n);
  }
  return data;
}

std::vector<float> roaming_vectors(const Scenario& scenario, int count, std::uint64_t seed) {
  World world(scenario, seed ^ 0x9E3779B97F4A7C15ULL);
  Rng rng(seed);
  const int actions = static_cast<int>(scenario.actions.size());
  const auto n = static_cast<std::size_t>(world.perception_size());
  std::vector<float> data(static_cast<std::size_t>(count) * n);
  for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) {
    world.perceive(data.data() + i * n);
    (void)world.step(rng.below(actions));
  }
  return data;
}

std::vector<float> som_training_vectors(const Scenario& scenario, std::uint64_t seed) {
  return scenario.som_data.method == SomDataMethod::kRandomPoses
             ? random_pose_vectors(scenario, scenario.som_data.count, seed)
             : roaming_vectors(scenario, scenario.som_data.count, seed);
}

}  // namespace wmaze::world
