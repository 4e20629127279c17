// app::run_on_devices: a wmaze run through real serial links (ARCOS + IR board + camera), i.e. PioneerRobot.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "robot/arcos_client.hpp"
#include "robot/ir_client.hpp"
#include "run/run_options.hpp"
#include "view/feed.hpp"

namespace wmaze::app {

// Where the devices are and how to drive them.
struct DeviceOptions {
  std::string pioneer;  // tty path or VID:PID[/SERIAL]
  std::string ir;
  std::string camera;   // the first --camera: sim:PATH (wmaze-sim's socket), dc1394:[GUID|INDEX] or files:PATH
  std::vector<std::string> more_cameras;  // further --camera sources (dc1394 / files), in the vector's order
  std::vector<std::string> calibrations;  // for dc1394 / files cameras: one file for all, or one per camera
  bool vision = false;  // perceive through the simulator's rendered images and the §3.4 pipeline ('I'), not 'F'
  std::string vision_config;  // with vision: the pipeline's settings (default scenarios/vision/SCENARIO.toml)
  unsigned baud = 9600;
  bool radio_preamble = false;  // ARIA's "WMS2\r" before SYNC0
  bool lab_timing = false;      // §3.2.2.1: do not stop between actions
  double avoid_trigger_m = 0.8;  // §3.2.2.3
  int trans_accel_mm_s2 = 2000;  // so a 1 s action is close to the simulator's constant-speed arc
  int rot_accel_deg_s2 = 300;
  std::string position_fix = "sim";  // sim (SIM_SET_POSE) | none | wall (§3.3 on sonar and odometry)
  double reconnect_window_s = 10.0;  // how long to keep reconnecting after a lost link (wall clock)
  int episode_redos = 3;             // how often a faulty episode is run again before the run gives up
  std::string sim_clock;  // wmaze-sim's control socket: keep step with its --lockstep clock (empty: no clock)
};
void add_device_options(CLI::App& cmd, DeviceOptions& d, bool with_paths);

struct DeviceRunResult {
  RunResult run;
  double robot_s = 0.0;  // robot time the run took (SIPs x SIP cycle)
  double wall_s = 0.0;
  std::uint64_t steps = 0, avoidances = 0, reconnects = 0;
  robot::LinkStats pioneer, ir;
  std::uint64_t ir_recovered = 0;  // detections seen only through the IRSTATUS level
  std::string perception;  // what the vectors came from
  std::uint64_t camera_frames = 0;  // perceptions fetched from the camera (image sets with vision)
  std::uint64_t fixes = 0;         // --position-fix wall: fixes run, and their robot time (with the drive to the start)
  double fix_robot_s = 0.0;
  std::string pioneer_identity, ir_identity;
  std::string fault;  // when the run gave up: why (the result then holds the episodes finished before)
};

// Gets the links' counters, the sonar ranges and the IR level after every action (the live view's link panel).
using LinkSink = std::function<void(const view::LinkCounters&)>;

// Connects both clients and the camera, runs the experiment (one robot, so trials run one after another),
// disconnects. Every episode is checked (found in fewer moves than the geometric floor from its start: a fault);
// a faulty one is run again up to d.episode_redos times. Throws robot::LinkError / io::IoError / UsageError /
// experiment::EpisodeFault; when the run had started, *finished (if given) gets what it finished and the counters.
[[nodiscard]] DeviceRunResult run_on_devices(const RunOptions& o, const Prepared& p, const DeviceOptions& d,
                                             const experiment::ProgressFn& progress = {},
                                             DeviceRunResult* finished = nullptr, const LinkSink& links = {});

// The episode check of a scenario: "found in M moves, below the floor of F from (x, y)" or empty.
[[nodiscard]] experiment::EpisodeCheck floor_check(const world::Scenario& s);

// summary.json's part of a device run: status (complete / partial), the fault, link counters, redone episodes.
[[nodiscard]] nlohmann::json device_summary(const DeviceRunResult& r);

// Prints the summary (as `wmaze train` does, plus robot time, real-time factor and link counters) or JSON, on stdout.
void print_device_run(const RunOptions& o, const Prepared& p, const DeviceRunResult& r, bool json,
                      const std::string& folder);

}  // namespace wmaze::app
