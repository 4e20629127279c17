// `wmaze reproduce lab-single-corner | lab-four-corner`: 40 evaluation episodes before and after 100 training
// episodes in the lab arena, the robot perceiving through rendered images and the vision pipeline.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <opencv2/core.hpp>

#include "experiment/results.hpp"
#include "run/journal.hpp"
#ifdef WMAZE_HAS_DEVICES
#include "run/device_run.hpp"
#include "run/sim_process.hpp"
#endif
#include "learn/random.hpp"
#include "reproduce/lab.hpp"
#include "run/live_view.hpp"
#include "run/progress.hpp"
#include "run/rendered_robot.hpp"
#include "report/report.hpp"
#include "sim/world/kinematics.hpp"
#include "run/sim_robot.hpp"
#include "run/trial_engine.hpp"
#include "vision/vision_config.hpp"
#include "run/vision_app.hpp"

namespace wmaze::app {

namespace {

// §3.3: the position fix puts the robot back "within a few inches on the x and y axis, and within 5-7 degrees on
// the orientation"; modelled as uniform start errors of this size, hidden from the learner.
constexpr double kResetErrorM = 0.08;
constexpr double kResetErrorDeg = 6.0;
constexpr int kDefaultTrials = 4;

struct ThesisRow {
  double before_moves, after_moves;
  int before_not_found, after_not_found;
};
constexpr ThesisRow kTable41{48.5, 23.6, 32, 8};
constexpr ThesisRow kTable42{46.0, 20.1, 30, 3};

struct Variant {
  std::string label;
  RunResult result;
};

// The config of the experiment's trials (the single corner: its first start only).
experiment::ExperimentConfig lab_config(const RunOptions& o, const Prepared& p, bool single_corner) {
  experiment::ExperimentConfig c = make_config(o, p);
  if (single_corner) {
    c.training_starts.starts.resize(1);
    c.evaluation_starts.starts.resize(1);
  }
  return c;
}

RunResult run_result(const experiment::ExperimentConfig& config, experiment::ExperimentResult result) {
  RunResult r;
  r.config = config;
  r.result = std::move(result);
  r.untrained = experiment::summarise(r.result, experiment::Phase::untrained);
  r.training = experiment::summarise(r.result, experiment::Phase::training);
  r.evaluation = experiment::summarise(r.result, experiment::Phase::evaluation);
  return r;
}

// A journal cell of the experiment: what its results depend on besides the config.
nlohmann::json lab_identity(const RunOptions& o, const Prepared& p, const std::string& robot) {
  return {{"robot", robot}, {"run_options", run_options_json(o)}, {"scenario_crc32", crc32_hex(p.scenario.text)}};
}

ExperimentCell rendered_cell(const RunOptions& o, const Prepared& p, bool single_corner,
                             const vision::VisionConfig& vcfg, const std::string& vision_text) {
  const world::Scenario& s = p.scenario.scenario;
  // OpenCV's own thread pool off, before any trial thread starts: a rendered robot's calls are regions of a
  // few thousand pixels, whose hand-off to the pool costs more than it saves (4.9 s wall and 7.4 s CPU for a
  // lab-four-corner trial with it, 4.1 s and 4.1 s without), and the trials already run one per thread.
  cv::setNumThreads(1);
  ExperimentCell c{lab_config(o, p, single_corner),
                   [&s, &vcfg, seed = o.seed](int trial) -> std::unique_ptr<experiment::Robot> {
                     return std::make_unique<RenderedCameraRobot>(
                         s, vcfg, learn::split_seed(seed, static_cast<std::uint64_t>(trial), learn::Stream::sensor_noise));
                   },
                   p.state_function(), lab_identity(o, p, "rendered-cameras")};
  c.identity["vision_config_crc32"] = crc32_hex(vision_text);
  return c;
}

ExperimentCell blob_finder_cell(const RunOptions& o, const Prepared& p, bool single_corner) {
  const world::Scenario& s = p.scenario.scenario;
  return {lab_config(o, p, single_corner),
          [&s, seed = o.seed](int trial) -> std::unique_ptr<experiment::Robot> {
            return std::make_unique<SimRobot>(
                s, learn::split_seed(seed, static_cast<std::uint64_t>(trial), learn::Stream::sensor_noise));
          },
          p.state_function(), lab_identity(o, p, "sim")};
}

#ifdef WMAZE_HAS_DEVICES
// The same trials through wmaze-sim: firmware cores on ptys, the emulated sonar ring and IR board, SIM_SET_POSE
// starts, every perception an image set from the camera socket through the pipeline (PioneerRobot).
DeviceRunResult run_over_sil(const RunOptions& o, const Prepared& p, bool single_corner, const experiment::ProgressFn& progress,
                             const LinkSink& links) {
  Prepared q = p;
  if (single_corner) q.scenario.scenario.starts.resize(1);
  SimProcess sim(sim_program(),
                 {"--speed", "max", "--lockstep", "--scenario", p.scenario.path.string(), "--seed", std::to_string(o.seed)});
  DeviceOptions d;
  d.sim_clock = sim.control_socket();  // one seed, one run
  d.pioneer = sim.pioneer();
  d.ir = sim.ir();
  d.camera = sim.camera();
  d.vision = true;
  DeviceRunResult r = run_on_devices(o, q, d, progress, nullptr, links);
  sim.stop();
  return r;
}
#endif

// Every move is preceded by a perception, and each episode ends with one more (the final tick).
std::int64_t frames_of(const experiment::ExperimentResult& r, int cameras) {
  std::int64_t n = 0;
  for (const experiment::EpisodeRecord& e : r.episodes) n += e.moves + 1;
  return n * cameras;
}

std::string per_forty(const experiment::PhaseSummary& s) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.1f/40", s.episodes > 0 ? 40.0 * s.not_found / s.episodes : 0.0);
  return buf;
}

// The level of a robot that learns nothing: every move uniformly random (epsilon 1, alpha 0), the same starts,
// start errors, avoidance and move limit, counted over the training phase (evaluation turns exploration off).
// Perception plays no part, so the blob-finder robot stands in for the cameras.
RunOptions random_walk_options(const RunOptions& base, int episodes_per_trial) {
  RunOptions o = base;
  o.alpha = 0.0;
  o.epsilon = 1.0;
  o.training = episodes_per_trial;
  o.evaluation = 1;
  o.untrained = false;
  return o;
}

// The floor over the starts the experiment uses (the first only for the single corner).
std::string floor_of(const world::Scenario& s, bool single_corner) {
  if (!single_corner) return floor_text(s);
  const int moves = world::floor_moves({s.starts[0].x_m, s.starts[0].y_m}, s.platform.centre, s.platform.radius_m,
                                       world::longest_move_m(s));
  return std::to_string(moves) + " moves from the one start (no learner does better)";
}


// The options of the experiment's trials: 40 evaluation episodes before and after 100 training, the fixed starts,
// the position fix's start errors.
RunOptions lab_options(const RunOptions& base, int trials) {
  RunOptions o = base;
  if (o.scenario == "sim") o.scenario = "lab";  // the default scenario of these experiments
  o.trials = trials > 0 ? trials : kDefaultTrials;
  o.training = 100;
  o.evaluation = 40;
  o.untrained = true;
  o.starts = "fixed";
  o.start_noise_m = kResetErrorM;
  o.start_noise_deg = kResetErrorDeg;
  return o;
}

// One lab experiment: what it runs with, then what it found.
struct LabRun {
  std::string id;
  bool single = false;
  RunOptions options;
  LoadedScenario scenario;
  vision::VisionConfig vision;
  std::string vision_text;  // the vision config file's text (its CRC is part of the journal identity)
  ThesisRow thesis{};
  // Results.
  std::vector<Variant> variants;  // rendered cameras, [over the SIL links], blob finder
  RunResult walk;                 // the random walk
  std::int64_t frames = 0;        // rendered and segmented
  double rendered_s = 0.0;        // wall time of the rendered-camera stage
  std::string sil_line;           // what the SIL run reports (empty without --sil)
};

LabRun prepare_lab(const std::string& id, int trials, const RunOptions& base) {
  LabRun r;
  r.id = id;
  r.single = id == "lab-single-corner";
  r.options = lab_options(base, trials);
  r.scenario = load_named_scenario(r.options.scenario);
  const std::filesystem::path shipped = shipped_file("scenarios/vision/lab.toml");
  r.vision = shipped.empty() ? vision::default_vision_config() : vision::load_vision_config(shipped);
  r.vision_text = shipped.empty() ? std::string("default") : read_file(shipped);
  if (r.vision.bins_per_camera() * static_cast<int>(r.scenario.scenario.cameras.size()) != r.scenario.scenario.perception_size()) {
    throw UsageError("reproduce " + id + ": the vision config's bins do not match the scenario's panels");
  }
  r.thesis = r.single ? kTable41 : kTable42;
  return r;
}

void print_lab_header(const LabRun& r) {
  const world::Scenario& s = r.scenario.scenario;
  std::printf("%s: lab arena (%s), %s; start error from the position fix ±%.2f m, ±%.0f deg (§3.3); lab sonar avoidance;\n"
              "  %d trial(s) x (40 evaluation episodes before, 100 training, 40 evaluation after), max %d moves;"
              " seed %llu; vs %s\n",
              r.id.c_str(), r.scenario.path.string().c_str(),
              r.single ? "one start (1.3, 1.3) facing the centre" : "starts (1.3,1.3) (4.76,1.3) (4.76,3.96) (1.3,3.96) in that order",
              kResetErrorM, kResetErrorDeg, r.options.trials, s.max_moves, static_cast<unsigned long long>(r.options.seed),
              r.single ? "Table 4.1" : "Table 4.2");
  std::printf("  perception: two rendered 640x480 wide-angle cameras -> undistort -> panel pipeline -> 36-D vector "
              "(vision config %s); SOM %dx%d on the scenario's roaming vectors\n",
              r.vision.source.c_str(), r.options.som_size, r.options.som_size);
}

constexpr int kRandomWalkEpisodes = 400;

#ifdef WMAZE_HAS_DEVICES
// The rendered-camera trials again over the SIL links, one after another (outside the journal).
void run_lab_over_sil(LabRun& r, const Prepared& p, view::LiveView* live) {
  const RunOptions& o = r.options;
  const std::int64_t total = static_cast<std::int64_t>(o.trials) * (o.training + 2 * o.evaluation);
  ProgressBar sil_bar("  " + r.id + " (over the SIL links)");
  const auto s0 = std::chrono::steady_clock::now();
  LinkSink links;
  if (live != nullptr) links = [feed = &live->feed()](const view::LinkCounters& c) { feed->set_links(c); };
  const DeviceRunResult d = run_over_sil(o, p, r.single, [&](const experiment::Progress& pr) { sil_bar.update(pr.episodes_done, total); },
                                         links);
  sil_bar.finish();
  char buf[256];
  std::snprintf(buf, sizeof buf, "  over the SIL links: %llu steps, %llu avoidances, %.0f s robot time in %.1f s wall (%.0fx real time), "
                "%llu image sets, %llu reconnects\n",
                static_cast<unsigned long long>(d.steps), static_cast<unsigned long long>(d.avoidances), d.robot_s,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count(), d.wall_s > 0 ? d.robot_s / d.wall_s : 0.0,
                static_cast<unsigned long long>(d.camera_frames), static_cast<unsigned long long>(d.reconnects));
  r.sil_line = buf;
  r.variants.push_back({"rendered cameras over the SIL links", d.run});
}
#endif

// Runs the rendered cameras, then the blob finder and the random walk (two stages of the journal), and with sil
// the SIL links; false for a shard (its trials are in the journal).
bool run_lab(LabRun& r, const Prepared& p, bool sil, TrialEngine& engine, view::LiveView* live) {
  const RunOptions& o = r.options;
  const world::Scenario& s = r.scenario.scenario;
  const auto show = [&](const std::string& what, bool links, bool images = false) {
    if (live == nullptr) return;
    view::RunInfo info = live_run_info(o, s, "reproduce " + r.id + " (" + what + ")", links);
    info.images = images;
    if (r.single) info.extra["starts"] = "the first only";
    live->stage(s, &p.som.som, info);
  };
  const auto r0 = std::chrono::steady_clock::now();
  show("rendered cameras", false, true);
  const std::vector<ExperimentCell> rendered{rendered_cell(o, p, r.single, r.vision, r.vision_text)};
  const auto rendered_results = engine.run_experiments(r.id + ".rendered", rendered, "  " + r.id + " (rendered cameras)");
  r.rendered_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
  const std::vector<ExperimentCell> plain{blob_finder_cell(o, p, r.single),
                                          blob_finder_cell(random_walk_options(o, kRandomWalkEpisodes), p, r.single)};
  show("blob finder and random walk", false);
  const auto plain_results = engine.run_experiments(r.id + ".blob-finder", plain, "  " + r.id + " (blob finder, random walk)");
  if (!rendered_results || !plain_results) return false;
  r.variants.push_back({"rendered cameras + pipeline", run_result(rendered[0].config, (*rendered_results)[0])});
  r.frames = frames_of(r.variants[0].result.result, static_cast<int>(s.cameras.size()));
#ifdef WMAZE_HAS_DEVICES
  if (sil) {
    show("over the SIL links", true);
    run_lab_over_sil(r, p, live);
  }
#else
  (void)sil;
#endif
  r.variants.push_back({"blob finder (same robot, no images)", run_result(plain[0].config, (*plain_results)[0])});
  r.walk = run_result(plain[1].config, (*plain_results)[1]);
  return true;
}

void write_lab(const LabRun& r, const Prepared& p, const std::filesystem::path& folder) {
  TrialEngine::write_results(folder / "rendered", r.variants[0].result, run_extra(r.options, p));
  for (std::size_t v = 1; v < r.variants.size(); ++v) {
    const bool over_sil = r.variants[v].label.find("SIL") != std::string::npos;
    TrialEngine::write_results(folder / (over_sil ? "sil" : "blob-finder"), r.variants[v].result, run_extra(r.options, p));
  }
}

// Table 4.1 or 4.2 with ours: before and after training, per variant, the thesis' row and the random walk.
void print_lab(const LabRun& r) {
  const world::Scenario& s = r.scenario.scenario;
  std::printf("\n  %-38s %-24s %-10s   %-24s %-10s\n", "mean moves per evaluation episode", "before training", "not found",
              "after 100 training", "not found");
  for (const Variant& v : r.variants) {
    std::printf("  %-38s %-24s %-10s   %-24s %-10s\n", v.label.c_str(), moves_with_ci(*v.result.untrained).c_str(),
                per_forty(*v.result.untrained).c_str(), moves_with_ci(*v.result.evaluation).c_str(),
                per_forty(*v.result.evaluation).c_str());
  }
  const ThesisRow& thesis = r.thesis;
  char tb[32], ta[32], nb[16], na[16];
  std::snprintf(tb, sizeof tb, "%.1f", thesis.before_moves);
  std::snprintf(ta, sizeof ta, "%.1f", thesis.after_moves);
  std::snprintf(nb, sizeof nb, "%d/40", thesis.before_not_found);
  std::snprintf(na, sizeof na, "%d/40", thesis.after_not_found);
  std::printf("  %-38s %-24s %-10s   %-24s %-10s\n", "thesis (one run on the real robot)", tb, nb, ta, na);
  std::printf("  %-38s %-24s %-10s   (%d episodes per trial, every move random)\n", "random walk (learns nothing)",
              moves_with_ci(*r.walk.training).c_str(), per_forty(*r.walk.training).c_str(), kRandomWalkEpisodes);
  const experiment::PhaseSummary& before = *r.variants[0].result.untrained;
  const experiment::PhaseSummary& after = *r.variants[0].result.evaluation;
  std::printf("\n  learning (rendered cameras): %.1f -> %.1f moves (%+.1f; thesis %+.1f), not found %s -> %s; the 95%% CIs %s\n",
              before.mean_moves, after.mean_moves, after.mean_moves - before.mean_moves, thesis.after_moves - thesis.before_moves,
              per_forty(before).c_str(), per_forty(after).c_str(),
              after.ci95_high < before.ci95_low ? "are apart (learned)" : "overlap (no clear learning)");
  std::printf("  geometric floor: %s\n", floor_of(s, r.single).c_str());
  std::printf("  ASSUMPTION: platform at (%.2f, %.2f), radius %.2f m: the thesis gives the lab goal only in Figs 4.1 and 4.3, "
              "which are not in its text (docs/vision.md)\n",
              s.platform.centre.x, s.platform.centre.y, s.platform.radius_m);
  std::printf("  %lld frames rendered and segmented in %.1f s (%.0f frames/s with the learner, all threads)\n",
              static_cast<long long>(r.frames), r.rendered_s, static_cast<double>(r.frames) / std::max(r.rendered_s, 1e-9));
  std::fputs(r.sil_line.c_str(), stdout);
}

nlohmann::json lab_json(const LabRun& r) {
  const world::Scenario& s = r.scenario.scenario;
  const ThesisRow& thesis = r.thesis;
  nlohmann::json j{{"experiment", r.id},
                   {"random_walk", experiment::to_json(*r.walk.training)},
                   {"platform", {s.platform.centre.x, s.platform.centre.y}},
                   {"thesis", {{"before", thesis.before_moves}, {"after", thesis.after_moves},
                               {"before_not_found", thesis.before_not_found}, {"after_not_found", thesis.after_not_found}}}};
  for (const Variant& v : r.variants) {
    j["variants"].push_back({{"label", v.label}, {"before", experiment::to_json(*v.result.untrained)},
                             {"after", experiment::to_json(*v.result.evaluation)}});
  }
  return j;
}

nlohmann::json reproduce_lab(const std::string& id, int trials, const RunOptions& base, const std::filesystem::path& folder,
                             bool sil, TrialEngine& engine, view::LiveView* live) {
#ifndef WMAZE_HAS_DEVICES
  if (sil) throw UsageError("--sil: this build has no device clients (host/robot)");
#endif
  LabRun r = prepare_lab(id, trials, base);
  const auto t0 = std::chrono::steady_clock::now();
  const Prepared p = prepare(r.options, r.scenario);
  print_lab_header(r);
  if (!run_lab(r, p, sil, engine, live)) return nullptr;  // a shard: its trials are in the journal
  write_lab(r, p, folder);
  print_lab(r);
  const nlohmann::json j = lab_json(r);
  std::ofstream(folder / "tables.json") << j.dump(2) << '\n';
  std::printf("  wall time %.1f s; run folder: %s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              folder.string().c_str());
  return j;
}

}  // namespace

nlohmann::json reproduce_lab_single_corner(const ExperimentContext& x) {
  return reproduce_lab(x.id, x.trials, x.base, x.folder, x.sil, x.engine, x.live);
}
nlohmann::json reproduce_lab_four_corner(const ExperimentContext& x) {
  return reproduce_lab(x.id, x.trials, x.base, x.folder, x.sil, x.engine, x.live);
}

}  // namespace wmaze::app
