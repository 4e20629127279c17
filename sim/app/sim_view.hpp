// wmaze-sim --view: what the simulator knows, published into a view::Store from its loop and served by the view
// server (tools/view): the true pose and its trail, the platform, the arena, the sonar ranges, the IR detector and
// the link counters. The simulator's watcher calls observe() at most ~30 times a second; it only reads the
// simulator, and writes the store only when its lock is free (a sample skipped otherwise).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/devices/simulator.hpp"
#include "view/server.hpp"
#include "view/store.hpp"

namespace wmaze::sim {

class SimView {
 public:
  static constexpr int kPeriodMs = 33;  // ~30 samples a second at most

  // Starts the server at `at` ([HOST:]PORT) and prints the URL (and, for an address beyond this machine, a
  // warning) on stderr. Throws std::invalid_argument for a bad address, std::runtime_error when it cannot be used.
  SimView(const std::string& at, const world::Scenario& scenario, const std::string& command);
  // Shows the pages the simulator stopped, prints what the server did.
  ~SimView();
  SimView(const SimView&) = delete;
  SimView& operator=(const SimView&) = delete;

  // From the simulator's thread (its watcher).
  void observe(const Simulator& sim);

 private:
  static constexpr std::size_t kMaxTrail = 4000;  // points of the trail of now (older halves dropped)

  view::Store store_;
  std::unique_ptr<view::Server> server_;
  // Touched by the simulator's thread only.
  std::vector<view::TrailPoint> trail_;
  std::uint64_t placements_ = 0;
  std::array<bool, kDeviceCount> was_open_{};
  std::array<bool, kDeviceCount> opened_once_{};
  std::int64_t reconnects_ = 0;
};

}  // namespace wmaze::sim
