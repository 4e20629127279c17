// The simulated robot in its arena: place it, perceive, act; plus the SOM's training data.
#pragma once

#include <cstdint>
#include <vector>

#include "blob_finder.hpp"
#include "geometry.hpp"
#include "kinematics.hpp"
#include "rng.hpp"
#include "scenario.hpp"

namespace wmaze::world {

struct StepResult {
  bool goal = false;      // the centre is inside the platform after the action
  bool obstacle = false;  // the avoidance behaviour rotated the robot (the step ended there)
  bool collided = false;  // the arc was cut short where the body met a wall
};

// One action = the exact constant-(v, w) arc for the step time, cut short where the body (robot
// radius) would touch a wall; then, unless the robot is on the platform (the episode ends there),
// the scenario's avoidance rule. Sensor noise, when the scenario asks for it, comes from a stream
// seeded by noise_seed and touches only the perceptual vector.
class World {
 public:
  World(Scenario scenario, std::uint64_t noise_seed);

  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] const BlobFinder& blob_finder() const { return finder_; }
  [[nodiscard]] int perception_size() const { return finder_.size(); }
  [[nodiscard]] const Pose& pose() const { return pose_; }

  // Puts the robot at the pose exactly; a centre closer than the robot radius to a wall (the body would
  // overlap it) is moved straight out to the radius.
  void place(const Pose& pose);
  StepResult step(int action);
  // Writes perception_size() floats (panel heights in pixels) into out.
  void perceive(float* out);
  [[nodiscard]] bool on_platform() const;
  // Moves the hidden platform (the non-stationary experiments of §4.2.2); its radius stays.
  void set_platform_centre(Vec2 centre) { scenario_.platform.centre = centre; }

 private:
  Scenario scenario_;
  BlobFinder finder_;
  Rng noise_;
  Pose pose_;
  HeadingTrig trig_;  // cos and sin of a heading, usually pose_'s: shared by perceive and step
};

// A pose uniformly at random: position where the body fits (robot radius from every wall), any heading.
[[nodiscard]] Pose random_pose(const Scenario& scenario, Rng& rng);

// SOM training vectors, row-major (count x perception size): uniformly random poses, or random
// roaming (a uniformly random action each step, with avoidance, the platform ignored) from the first start.
[[nodiscard]] std::vector<float> random_pose_vectors(const Scenario& scenario, int count, std::uint64_t seed);
[[nodiscard]] std::vector<float> roaming_vectors(const Scenario& scenario, int count, std::uint64_t seed);
// Whichever the scenario's som_data says, with its count.
[[nodiscard]] std::vector<float> som_training_vectors(const Scenario& scenario, std::uint64_t seed);

}  // namespace wmaze::world
