// Foster, Morris & Dayan's own task (docs/models.md §4): a simulated rat swims in a circular pool in small
// continuous steps until it reaches a hidden platform or the trial times out; four trials a day from the cardinal
// starts; the reference memory task (one platform, moved late) and delayed matching-to-place (a new platform every
// day). No cameras and no robot: the agent's position is known, as in the paper.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "learn/fmd.hpp"
#include "learn/place_field.hpp"

namespace wmaze::experiment {

struct PoolScenario {
  std::string name = "fmd_pool";
  std::vector<std::string> assumptions;
  double radius_m = 1.0;
  double platform_radius_m = 0.05;
  std::vector<std::array<double, 2>> starts;     // the cardinal points, near the wall
  std::vector<std::array<double, 2>> platforms;  // candidate platform sites
  double speed_mps = 0.3;
  double step_s = 0.1;
  double timeout_s = 120.0;
  double momentum = 2.0 / 3.0;  // share of the previous heading in each step's direction
  int trials_per_day = 4;
  int reference_days = 9;
  int reference_platform = 0;     // index into platforms
  int reference_move_day = 8;     // 1-based day from which the platform is at reference_moved_platform; 0: never
  int reference_moved_platform = 4;
  int dmp_days = 9;
  learn::PlaceFieldLayout field{};  // the disc of the pool; sigma and spacing from the file
};

// Reads a pool scenario (TOML). Errors name the file, the line and the field (std::runtime_error); unknown keys
// are errors.
[[nodiscard]] PoolScenario load_pool_scenario(const std::filesystem::path& file);

enum class PoolTask { reference, dmp };

struct PoolConfig {
  PoolScenario scenario{};
  learn::FmdParams model{};
  PoolTask task = PoolTask::dmp;
  int rats = 20;
  std::uint64_t seed = 2008;
  int threads = 0;  // 0: all cores; the results do not depend on it
};

struct PoolResult {
  int rats = 0;
  int days = 0;
  int trials_per_day = 0;
  std::vector<double> latency_s;   // [rat][day][trial]
  std::vector<int> platform;       // [rat][day]: the platform site of that day
  std::int64_t steps = 0;          // time steps simulated, all rats
  [[nodiscard]] double latency(int rat, int day, int trial) const {
    return latency_s[static_cast<std::size_t>((rat * days + day) * trials_per_day + trial)];
  }
};

// The rats in parallel; rat r draws from the streams split from (seed, r).
[[nodiscard]] PoolResult run_pool(const PoolConfig& config);

}  // namespace wmaze::experiment
