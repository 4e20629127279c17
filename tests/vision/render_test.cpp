// The renderer: ground truth agrees with the blob finder, pixels have the panel colours, lens and scenario keys.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "sim/world/blob_finder.hpp"
#include "sim/world/render.hpp"
#include "vision_test_util.hpp"

namespace wmaze::world {
namespace {

using vision::testing::lab;

Scenario ideal_lab() {
  Scenario s = lab();
  s.render.lens = {};
  s.render.exposure_min = s.render.exposure_max = 1.0;
  s.render.colour_temperature_min_k = s.render.colour_temperature_max_k = 6500.0;
  s.render.vignetting = s.render.noise_sigma = s.render.blur_sigma_px = 0.0;
  return s;
}

TEST(Render, without_distortion_the_truth_boxes_are_the_blob_finders_blobs) {
  const Scenario s = ideal_lab();
  Renderer r(s);
  const Pose pose{2.0, 2.5, 0.7};
  for (int c = 0; c < r.camera_count(); ++c) {
    const auto truth = r.truth(pose, c);
    int in_pinhole = 0;
    for (const PanelTruth& t : truth) {
      ASSERT_TRUE(t.in_pinhole) << "panel " << t.panel;
      ++in_pinhole;
      EXPECT_NEAR(t.left_px, t.pinhole.left_px, 0.01);
      EXPECT_NEAR(t.right_px, t.pinhole.right_px, 0.01);
      EXPECT_NEAR(t.top_px, t.pinhole.top_px, 0.51);
      EXPECT_NEAR(std::min(t.bottom_px, 480.0), t.pinhole.bottom_px, 0.51);
    }
    EXPECT_GT(in_pinhole, 2);
  }
}

TEST(Render, pixels_inside_a_truth_box_have_the_panels_colour) {
  const Scenario s = lab();  // with the lens: the truth is in the distorted image
  Renderer r(s);
  Rng rng(1);
  cv::Mat img;
  const Pose pose{1.3, 1.3, 0.8};
  r.render(pose, 0, Lighting{}, rng, img);
  ASSERT_EQ(img.type(), CV_8UC3);
  ASSERT_EQ(img.cols, 640);
  ASSERT_EQ(img.rows, 480);
  const auto truth = r.truth(pose, 0);
  ASSERT_FALSE(truth.empty());
  for (const PanelTruth& t : truth) {
    if (t.right_px - t.left_px < 4.0) continue;
    // The middle of the box at the horizon row is panel (panels always cross the horizon).
    const int u = static_cast<int>(0.5 * (t.left_px + t.right_px));
    const cv::Vec3b px = img.at<cv::Vec3b>(240, u);
    const Rgb want = s.render.panel_rgb[static_cast<std::size_t>(t.colour)];
    EXPECT_NEAR(px[2], want.r, 30) << colour_name(t.colour) << " at column " << u;
    EXPECT_NEAR(px[1], want.g, 30) << colour_name(t.colour) << " at column " << u;
    EXPECT_NEAR(px[0], want.b, 30) << colour_name(t.colour) << " at column " << u;
    // Just outside the box on the left, no longer that panel: wall (or another surface).
    const int outside = static_cast<int>(t.left_px) - 2;
    if (outside >= 0) {
      const cv::Vec3b o = img.at<cv::Vec3b>(240, outside);
      EXPECT_GT(std::abs(o[0] - px[0]) + std::abs(o[1] - px[1]) + std::abs(o[2] - px[2]), 60) << "column " << outside;
    }
  }
}

TEST(Render, green_and_yellow_panels_have_a_black_strip_above_them) {
  const Scenario s = ideal_lab();
  Renderer r(s);
  Rng rng(1);
  cv::Mat img;
  const Pose pose{3.0, 2.6, 1.5708 - 0.7854};  // camera 0 looks north at the green panels
  r.render(pose, 0, Lighting{}, rng, img);
  int checked = 0;
  for (const PanelTruth& t : r.truth(pose, 0)) {
    if (t.colour != Colour::kGreen || t.right_px - t.left_px < 4.0) continue;
    const int u = static_cast<int>(0.5 * (t.left_px + t.right_px));
    const int above = static_cast<int>(t.top_px) - 2;
    const cv::Vec3b px = img.at<cv::Vec3b>(above, u);
    EXPECT_LT(px[0] + px[1] + px[2], 3 * 40) << "above the green panel at column " << u;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(Render, same_seed_same_image_and_noise_changes_it) {
  const Scenario s = lab();
  Renderer r(s);
  cv::Mat a, b, c;
  Rng r1(5), r2(5), r3(6);
  const Pose pose{4.0, 3.0, 2.0};
  r.render(pose, 1, draw_lighting(s.render, r1), r1, a);
  r.render(pose, 1, draw_lighting(s.render, r2), r2, b);
  r.render(pose, 1, draw_lighting(s.render, r3), r3, c);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
}

TEST(Render, regions_drawn_on_demand_equal_the_whole_image_there) {
  const Scenario s = lab();
  Renderer whole(s), parts(s);
  const std::vector<cv::Rect> regions{{0, 230, 640, 12}, {5, 0, 9, 120}, {300, 40, 30, 200}, {620, 100, 20, 142}, {310, 50, 4, 4}};
  cv::Mat full, piece;
  for (const Pose pose : {Pose{4.0, 3.0, 2.0}, Pose{1.3, 1.3, 0.8}}) {
    for (int c = 0; c < 2; ++c) {
      Rng r1(9), r2(9);
      whole.render(pose, c, draw_lighting(s.render, r1), r1, full, 242);
      parts.start_frame(pose, c, draw_lighting(s.render, r2), r2, piece, 242);
      for (const cv::Rect& r : regions) parts.draw_region(c, r);
      for (const cv::Rect& r : regions) EXPECT_EQ(cv::norm(full(r), piece(r), cv::NORM_INF), 0.0) << r;
      EXPECT_GT(cv::norm(full(regions[0]), cv::NORM_L1), 0.0);  // something was drawn
    }
  }
}

TEST(Render, a_full_frame_after_top_rows_equals_a_full_frame_first) {
  const Scenario s = lab();
  Renderer top_first(s), full_first(s);  // the lens map is made row by row as frames first need the rows
  cv::Mat a, b;
  Rng r1(3), r2(3);
  const Pose pose{2.0, 2.5, 0.4};
  top_first.render(pose, 0, draw_lighting(s.render, r1), r1, a, 242);
  Rng again(3);
  top_first.render(pose, 0, draw_lighting(s.render, again), again, a);
  full_first.render(pose, 0, draw_lighting(s.render, r2), r2, b);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(b.rowRange(300, 480), cv::NORM_L1), 0.0);  // the bottom rows are drawn
}

TEST(Render, the_lens_round_trip_is_exact) {
  const Scenario s = lab();
  const LensModel lens(s.cameras[0], s.render.lens);
  std::vector<cv::Point2d> pixels{{0.0, 0.0}, {639.0, 479.0}, {320.0, 10.0}, {5.0, 240.0}, {400.0, 300.0}};
  const auto rays = lens.undistort(pixels);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const cv::Point2d back = lens.distort(rays[i]);
    EXPECT_NEAR(back.x, pixels[i].x, 1e-6);
    EXPECT_NEAR(back.y, pixels[i].y, 1e-6);
  }
  // Barrel distortion: the image corner sees farther out than a pinhole would.
  EXPECT_GT(std::abs(rays[0].x), 319.5 / 320.0);
}

TEST(Render, a_lens_that_folds_the_image_is_refused) {
  Scenario s = lab();
  s.render.lens.k1 = -0.9;
  EXPECT_THROW(Renderer{s}, ScenarioError);
}

TEST(Render, scenario_render_keys_are_checked) {
  const std::string good = R"(
[render.lighting]
exposure = [0.8, 1.2]
)";
  auto text = [](const std::string& extra) {
    std::ifstream in(vision::testing::source_file("scenarios/sim.toml"));
    std::stringstream s;
    s << in.rdbuf();
    return s.str() + extra;
  };
  const Scenario s = parse_scenario(text(good), "sim+render");
  EXPECT_DOUBLE_EQ(s.render.exposure_min, 0.8);
  EXPECT_DOUBLE_EQ(s.render.exposure_max, 1.2);
  try {
    (void)parse_scenario(text("[render]\nwall_colour = [1, 2, 3]\n"), "bad.toml");
    FAIL() << "an unknown key must be refused";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("render.wall_colour: unknown key"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_scenario(text("[render.lighting]\nexposure = [1.2, 0.8]\n"), "x"), ScenarioError);
  EXPECT_THROW((void)parse_scenario(text("[render.colours]\nblue = [0, 300, 0]\n"), "x"), ScenarioError);
  EXPECT_THROW((void)parse_scenario(text("[render.lens]\nk4 = 0.1\n"), "x"), ScenarioError);
}

}  // namespace
}  // namespace wmaze::world
