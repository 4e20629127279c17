// SimView: the simulator's state into the view's store, and the server around it.
#include "sim_view.hpp"

#include <chrono>
#include <cmath>

#include "view/options.hpp"
#include "view/scene.hpp"

namespace wmaze::sim {

namespace {

nlohmann::json sim_hello(const world::Scenario& scenario, const std::string& command) {
  // mode "live" with no SOM, no learner and no episodes: the page shows the arena, the robot and the links only.
  return {{"mode", "live"},       {"simulator", true}, {"learner", false},
          {"links", true},        {"command", command}, {"scene", view::scene_json(scenario)},
          {"run", {{"trials", 0}, {"episodes_per_trial", 0}}}};
}

}  // namespace

SimView::SimView(const std::string& at, const world::Scenario& scenario, const std::string& command)
    : store_(scenario.platform.centre.x, scenario.platform.centre.y) {
  const view::Endpoint endpoint = view::parse_endpoint("--view", at);
  server_ = std::make_unique<view::Server>(endpoint, sim_hello(scenario, command), &store_);
  view::announce("wmaze-sim", "--view", at, endpoint, *server_, "sees the simulated robot");
}

SimView::~SimView() {
  store_.mark_finished();
  server_->flush(std::chrono::milliseconds(200));
  view::print_stats("wmaze-sim", *server_);
}

void SimView::observe(const Simulator& sim) {
  // A client that opens a link it had open before (after a close, a hang-up, a reset) reconnects; seen at this
  // watcher's pace, so a close and reopen within one period is missed.
  for (int i = 0; i < kDeviceCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const bool open = sim.link_open(static_cast<Device>(i));
    if (open && !was_open_[k]) {
      if (opened_once_[k]) ++reconnects_;
      opened_once_[k] = true;
    }
    was_open_[k] = open;
  }
  const RobotBody& body = sim.body();
  const world::Pose& pose = body.pose();
  if (body.placements() != placements_) {  // put somewhere new (an episode's start): a new trail
    placements_ = body.placements();
    if (trail_.size() > 1 && store_.watched()) store_.add_recent_trail(trail_);
    trail_.clear();
  }
  const view::TrailPoint here{static_cast<float>(pose.x_m), static_cast<float>(pose.y_m)};
  if (trail_.empty() || std::hypot(here.x_m - trail_.back().x_m, here.y_m - trail_.back().y_m) >= 0.01F) {
    if (trail_.size() >= kMaxTrail) trail_.erase(trail_.begin(), trail_.begin() + kMaxTrail / 2);
    trail_.push_back(here);
  }
  if (!store_.watched()) return;  // nobody looks: nothing is published
  view::LinkCounters links;
  const DeviceCounters pioneer = sim.counters(Device::kPioneer);
  const DeviceCounters ir = sim.counters(Device::kIr);
  // Frames both ways: what the client sent the device (decoded by it) and what the device sent the client.
  links.pioneer_frames = static_cast<std::int64_t>(pioneer.frames + pioneer.frames_sent);
  links.ir_frames = static_cast<std::int64_t>(ir.frames + ir.frames_sent);
  links.frames = links.pioneer_frames + links.ir_frames;
  links.rejected = static_cast<std::int64_t>(pioneer.rejected_bytes) + ir.rejected_bytes;
  links.reconnects = reconnects_;
  links.sonar_m.resize(16);
  for (int d = 0; d < 16; ++d) links.sonar_m[static_cast<std::size_t>(d)] = static_cast<float>(body.last_range_m(d));
  if (!sim.on_qemu()) {  // under QEMU the IR board's state is inside the image
    links.ir = sim.board().state().detected ? 1 : 0;
    links.ir_events = sim.board().platforms_sent();
  }
  store_.set_links(links);
  store_.try_publish([&](view::LiveSample& s) {
    s.episode = static_cast<int>(placements_);
    s.step = 0;
    s.pose = {pose.x_m, pose.y_m, pose.heading_rad};
    s.trail = trail_;
    s.platform_x_m = sim.scenario().platform.centre.x;
    s.platform_y_m = sim.scenario().platform.centre.y;
    s.clock_ms = sim.now_ms();
  });
}

}  // namespace wmaze::sim
