// The SOM of a scenario: trained on the scenario's training vectors, or loaded from a cache keyed by what made it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "learn/som.hpp"
#include "sim/world/scenario.hpp"

namespace wmaze::app {

struct SomRequest {
  int width = 8;
  int height = 8;
  std::uint64_t seed = 1;  // the experiment seed (the SOM's streams are split from it)
  learn::SomTraining training{};
  std::filesystem::path cache_dir;  // empty: no cache
};

struct SomResult {
  learn::Som som{1, 1, 1};
  learn::SomMeta meta;
  bool from_cache = false;
  std::filesystem::path file;  // the cache file, when there is one
};

// A 64-bit FNV-1a digest of the scenario text, the seed and every training parameter: the cache key.
[[nodiscard]] std::string som_cache_key(const std::string& scenario_text, const SomRequest& request);

// Trains (SOM data from the scenario's som_data rule) or loads the cached map.
[[nodiscard]] SomResult scenario_som(const world::Scenario& scenario, const std::string& scenario_text,
                                     const SomRequest& request);

}  // namespace wmaze::app
