// A test fixture with the simulated maze loaded and its default SOM trained once per test suite.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "run/run_options.hpp"

namespace wmaze::app::testing {

class OnTheSimMaze : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = std::make_unique<LoadedScenario>(load_named_scenario(std::string(WMAZE_SOURCE_DIR) + "/scenarios/sim.toml"));
    RunOptions o;
    o.no_cache = true;
    prepared_ = std::make_unique<Prepared>(prepare(o, *scenario_));
  }
  static void TearDownTestSuite() {
    prepared_.reset();
    scenario_.reset();
  }
  static RunResult run_with(RunOptions o) {
    o.no_cache = true;
    return run(o, *prepared_);
  }
  inline static std::unique_ptr<LoadedScenario> scenario_;
  inline static std::unique_ptr<Prepared> prepared_;
};

}  // namespace wmaze::app::testing
