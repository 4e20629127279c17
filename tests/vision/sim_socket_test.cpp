// wmaze-sim's rendered cameras over its socket ('I', 'C'): the panel pipeline on the served images against the
// renderer's ground truth and the blob vector ('F') at the same pose; frames deterministic per seed and frame
// index; a short lab training run through the ptys perceiving through images (wmaze run --vision).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include <asio/io_context.hpp>

#include "run/camera_perception.hpp"
#include "run/device_run.hpp"
#include "io/serial_port.hpp"
#include "io/sim_camera.hpp"
#include "io/sim_socket_camera.hpp"
#include "run/run_options.hpp"
#include "run/sim_process.hpp"
#include "sim/world/render.hpp"
#include "sim/world/rng.hpp"
#include "vision/compare.hpp"
#include "run/vision_app.hpp"
#include "vision_test_util.hpp"

namespace wmaze {
namespace {

std::unique_ptr<app::SimProcess> start_lab_sim(const std::string& seed = "7") {
  return std::make_unique<app::SimProcess>(WMAZE_SIM_PROGRAM,
                                           std::vector<std::string>{"--scenario", "lab", "--speed", "max", "--seed", seed});
}

void place(const app::SimProcess& sim, const world::Pose& p) {
  std::ostringstream line;
  line << "pose " << p.x_m << ' ' << p.y_m << ' ' << p.heading_rad * 180.0 / std::numbers::pi;
  ASSERT_EQ(sim.control(line.str()), "ok");
}

TEST(SimSocketCamera, lens_models_are_the_renderers) {
  auto sim = start_lab_sim();
  io::SimImageLink link(sim->camera());
  const world::Scenario lab = vision::testing::lab();
  const world::Renderer renderer(lab);
  EXPECT_EQ(link.scenario(), "lab");
  ASSERT_EQ(static_cast<int>(link.cameras().size()), renderer.camera_count());
  for (int c = 0; c < renderer.camera_count(); ++c) {
    const io::SimCameraModel& m = link.cameras()[static_cast<std::size_t>(c)];
    EXPECT_EQ(m.image_size, renderer.lens(c).image_size());
    EXPECT_NEAR(m.heading_deg, lab.cameras[static_cast<std::size_t>(c)].heading_rad * 180.0 / std::numbers::pi, 1e-9);
    for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(m.camera_matrix(i / 3, i % 3), renderer.lens(c).camera_matrix()(i / 3, i % 3));
    for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(m.distortion[i], renderer.lens(c).distortion()[i]);
  }
}

// The images a client gets are the pose's: the pipeline finds the panels of the ground truth with their heights,
// and its vector agrees with the simulator's blob-finder vector at the same pose.
TEST(SimSocketCamera, served_images_give_the_panels_of_the_ground_truth_and_the_blob_vector) {
  auto sim = start_lab_sim();
  const world::Scenario lab = vision::testing::lab();
  const world::Renderer renderer(lab);
  auto perception = app::sim_socket_perception(sim->camera(), vision::testing::lab_config(), "lab", lab.perception_size());
  asio::io_context io;
  io::SimCamera blobs(io);
  blobs.connect(sim->camera());

  world::Rng rng(11);
  int visible = 0, found = 0, bins = 0, bins_close = 0;
  std::vector<double> height_errors;
  for (int k = 0; k < 12; ++k) {
    const world::Pose pose{rng.uniform(0.8, 5.26), rng.uniform(0.8, 4.46), rng.uniform(-std::numbers::pi, std::numbers::pi)};
    place(*sim, pose);
    const std::vector<float> v = perception->perceive();
    const std::vector<float> blob = blobs.frame();
    ASSERT_EQ(v.size(), blob.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] == 0.0f && blob[i] == 0.0f) continue;
      ++bins;
      if (std::abs(v[i] - blob[i]) <= 3.0f) ++bins_close;
    }
    for (int c = 0; c < renderer.camera_count(); ++c) {
      std::vector<world::PanelTruth> truth = renderer.truth(pose, c);
      std::erase_if(truth, [](const world::PanelTruth& t) { return !t.fully_visible; });
      const std::vector<vision::ReferencePanel> reference = vision::testing::pinhole_reference(truth);
      const auto& panels = perception->panels()[static_cast<std::size_t>(c)];
      const std::vector<int> match = vision::match_to_reference(panels, reference);
      for (std::size_t r = 0; r < reference.size(); ++r) {
        ++visible;
        if (match[r] < 0) continue;
        ++found;
        const double truth_height = reference[r].bottom_px - reference[r].top_px;
        height_errors.push_back(std::abs(panels[static_cast<std::size_t>(match[r])].height_px - truth_height));
      }
    }
  }
  ASSERT_GT(visible, 40);
  std::sort(height_errors.begin(), height_errors.end());
  const double median = height_errors[height_errors.size() / 2];
  std::printf("over 12 poses: %d / %d fully visible panels found, median height error %.1f px, %d / %d non-empty bins within 3 px "
              "of the blob vector\n",
              found, visible, median, bins_close, bins);
  EXPECT_GE(found, visible * 95 / 100);
  EXPECT_LE(median, 2.0);
  EXPECT_GE(bins_close, bins * 85 / 100);
  const nlohmann::json s = nlohmann::json::parse(sim->control("stat"));
  EXPECT_EQ(s["camera_images"].get<int>(), 12);
}

TEST(SimSocketCamera, frames_depend_only_on_the_seed_the_frame_index_and_the_pose) {
  auto a = start_lab_sim("7");
  auto b = start_lab_sim("7");
  auto other = start_lab_sim("8");
  const world::Pose pose{2.0, 2.5, 0.3};
  for (auto* s : {a.get(), b.get(), other.get()}) place(*s, pose);
  io::SimImageLink la(a->camera()), lb(b->camera()), lo(other->camera());
  std::vector<cv::Mat> fa0, fa1, fb0, fb1, fo0;
  EXPECT_EQ(la.fetch(fa0), 0u);
  EXPECT_EQ(la.fetch(fa1), 1u);
  EXPECT_EQ(lb.fetch(fb0), 0u);
  EXPECT_EQ(lb.fetch(fb1), 1u);
  EXPECT_EQ(lo.fetch(fo0), 0u);
  ASSERT_EQ(fa0.size(), 2u);
  auto same = [](const cv::Mat& x, const cv::Mat& y) { return x.size() == y.size() && cv::norm(x, y, cv::NORM_INF) == 0.0; };
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(fa0[c].size(), cv::Size(640, 480));
    EXPECT_TRUE(same(fa0[c], fb0[c])) << "camera " << c << ": same seed, same frame index, same pose";
    EXPECT_TRUE(same(fa1[c], fb1[c]));
    EXPECT_FALSE(same(fa0[c], fa1[c])) << "camera " << c << ": the next frame has its own lighting and noise";
    EXPECT_FALSE(same(fa0[c], fo0[c])) << "camera " << c << ": another seed";
  }
  EXPECT_FALSE(same(fa0[0], fa0[1]));  // the two cameras look different ways
  // A source of one camera takes the set another camera's source has not yet taken (a pair is one moment).
  auto link = std::make_shared<io::SimImageLink>(a->camera());
  io::SimSocketCamera left(link, 0), right(link, 1);
  cv::Mat l, r;
  ASSERT_TRUE(left.grab(l));
  ASSERT_TRUE(right.grab(r));
  EXPECT_EQ(link->sets(), 1u);
  ASSERT_TRUE(left.grab(l));
  EXPECT_EQ(link->sets(), 2u);
  EXPECT_THROW(io::SimSocketCamera(link, 2), io::CameraError);
}

TEST(SimSocketCamera, a_scenario_mismatch_and_a_missing_simulator_are_clear_errors) {
  auto sim = start_lab_sim();
  EXPECT_THROW((void)app::sim_socket_perception(sim->camera(), vision::testing::lab_config(), "sim", 54), app::VisionInputError);
  EXPECT_THROW((void)app::sim_socket_perception(sim->camera(), vision::testing::lab_config(), "lab", 54), app::VisionInputError);
  EXPECT_THROW(io::SimImageLink("sim:/nonexistent/camera.sock"), io::CameraError);
}

// A scenario whose lens folds the image over cannot be rendered: the simulator still serves 'F', and says why it
// serves no images ('I' with zero cameras and a message, 'C' with an error).
TEST(SimSocketCamera, a_scenario_that_cannot_be_rendered_gets_a_message_instead_of_images) {
  std::ifstream in(vision::testing::source_file("scenarios/lab.toml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string toml = text.str();
  const std::string k1 = "k1 = -0.28";
  ASSERT_NE(toml.find(k1), std::string::npos);
  toml.replace(toml.find(k1), k1.size(), "k1 = -0.6");  // barrel distortion that turns back inside the image
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("vision_sil_fold_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "folded.toml";
  std::ofstream(file) << toml;
  {
    app::SimProcess sim(WMAZE_SIM_PROGRAM, {"--scenario", file.string(), "--speed", "max"});
    asio::io_context io;
    io::SimCamera raw(io);
    raw.connect(sim.camera());
    EXPECT_EQ(raw.frame().size(), 36u);
    try {
      (void)raw.images();
      ADD_FAILURE() << "images from a scenario that cannot be rendered";
    } catch (const io::IoError& e) {
      EXPECT_NE(std::string(e.what()).find("folds over"), std::string::npos) << e.what();
    }
    EXPECT_EQ(raw.frame().size(), 36u);  // the stream is still in step
    EXPECT_NE(raw.camera_info().find("\"error\""), std::string::npos);
    EXPECT_THROW(io::SimImageLink(sim.camera()), io::CameraError);
  }
  std::filesystem::remove_all(dir);
}

// wmaze run --scenario lab --vision through the ptys: a few episodes complete, every perception from images.
TEST(SimSocketTraining, a_short_lab_run_through_the_ptys_perceives_through_images) {
  auto sim = start_lab_sim();
  app::RunOptions o;
  o.scenario = "lab";
  o.training = 2;
  o.evaluation = 1;
  o.untrained = false;
  o.starts = "fixed";
  o.threads = 1;
  o.cache_dir = WMAZE_TEST_CACHE_DIR;
  const app::Prepared p = app::prepare(o, app::load_named_scenario(vision::testing::source_file("scenarios/lab.toml")));
  app::DeviceOptions d;
  d.pioneer = sim->pioneer();
  d.ir = sim->ir();
  d.camera = sim->camera();
  d.vision = true;
  const app::DeviceRunResult r = app::run_on_devices(o, p, d);
  ASSERT_EQ(r.run.result.episodes.size(), 3u);
  ASSERT_TRUE(r.run.evaluation.has_value());
  std::uint64_t moves = 0;
  for (const auto& e : r.run.result.episodes) moves += static_cast<std::uint64_t>(e.moves);
  EXPECT_GT(moves, 3u);
  std::string redone;
  for (const auto& x : r.run.result.redos) redone += " [episode " + std::to_string(x.episode) + ": " + x.reason + "]";
  EXPECT_TRUE(r.run.result.redos.empty()) << "episodes redone on a clean link:" << redone;
  EXPECT_EQ(r.steps, moves);
  // One image set per perception: one before every move and one after each episode's last.
  EXPECT_EQ(r.camera_frames, moves + 3);
  const nlohmann::json s = nlohmann::json::parse(sim->control("stat"));
  EXPECT_EQ(s["camera_images"].get<std::uint64_t>(), r.camera_frames);
  EXPECT_NE(r.perception.find("panel pipeline"), std::string::npos);
}

}  // namespace
}  // namespace wmaze

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
