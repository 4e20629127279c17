// The pipeline: config file, colour rules, panels from drawn and rendered images, perceptual-vector bins.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "sim/world/render.hpp"
#include "vision/compare.hpp"
#include "vision/median3.hpp"
#include "vision/panel_pipeline.hpp"
#include "vision/vision_config.hpp"
#include "vision_test_util.hpp"

namespace wmaze::vision {
namespace {

TEST(Median3, equals_opencvs_median_blur_on_wide_narrow_and_tiny_images) {
  cv::RNG rng(3);
  cv::Mat scratch;
  for (const cv::Size size : {cv::Size(640, 240), cv::Size(12, 240), cv::Size(7, 9), cv::Size(5, 3), cv::Size(1, 1), cv::Size(33, 1)}) {
    cv::Mat src(size, CV_8UC3);
    rng.fill(src, cv::RNG::UNIFORM, 0, 256);
    cv::Mat expected, got;
    cv::medianBlur(src, expected, 3);
    median3x3(src, got, scratch);
    EXPECT_EQ(cv::norm(expected, got, cv::NORM_INF), 0.0) << size.width << " x " << size.height;
  }
}

TEST(VisionConfig, the_shipped_file_equals_the_built_in_defaults) {
  const VisionConfig file = testing::lab_config();
  const VisionConfig def = default_vision_config();
  EXPECT_EQ(file.median_passes, def.median_passes);
  EXPECT_EQ(file.side_rows, def.side_rows);
  EXPECT_EQ(file.bins, def.bins);
  for (std::size_t c = 0; c < file.rules.size(); ++c) {
    EXPECT_DOUBLE_EQ(file.rules[c].hue_min_deg, def.rules[c].hue_min_deg);
    EXPECT_DOUBLE_EQ(file.rules[c].hue_max_deg, def.rules[c].hue_max_deg);
    EXPECT_DOUBLE_EQ(file.rules[c].saturation_min, def.rules[c].saturation_min);
    EXPECT_DOUBLE_EQ(file.rules[c].value_min, def.rules[c].value_min);
    EXPECT_DOUBLE_EQ(file.rules[c].rgb_margin, def.rules[c].rgb_margin);
    EXPECT_EQ(file.rules[c].dominant, def.rules[c].dominant);
  }
}

TEST(VisionConfig, bad_keys_and_values_name_file_line_and_key) {
  try {
    (void)parse_vision_config("[pipeline]\nmedian_passes = 2\nmedian_size = 3\n", "v.toml");
    FAIL();
  } catch (const VisionConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("v.toml:3: pipeline.median_size: unknown key"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_vision_config("[pipeline]\nmedian_ksize = 4\n", "v"), VisionConfigError);
  EXPECT_THROW((void)parse_vision_config("[colours.blue]\ndominant = \"bx\"\n", "v"), VisionConfigError);
  EXPECT_THROW((void)parse_vision_config("[colours.red]\nhue_deg = [400, 10]\n", "v"), VisionConfigError);
  EXPECT_THROW((void)parse_vision_config("[geometry]\ncamera_height_m = 1.0\n", "v"), VisionConfigError);
  const VisionConfig c = parse_vision_config("[bins]\nblue = 2\n[colours.green]\nrgb_margin = 10\n", "v");
  EXPECT_EQ(c.bins[0], 2);
  EXPECT_DOUBLE_EQ(c.rules[1].rgb_margin, 10.0);
}

TEST(ColourRules, panel_colours_pass_their_own_rule_only_and_the_wall_none) {
  const VisionConfig c = default_vision_config();
  // BGR of the rendered panel colours, the wall, the black strip and the floor.
  const std::array<cv::Vec3b, 4> panels{cv::Vec3b(170, 70, 30), cv::Vec3b(60, 140, 40), cv::Vec3b(40, 200, 225), cv::Vec3b(35, 35, 180)};
  const std::array<cv::Vec3b, 3> others{cv::Vec3b(190, 200, 205), cv::Vec3b(25, 25, 25), cv::Vec3b(90, 100, 110)};
  for (std::size_t p = 0; p < panels.size(); ++p) {
    for (std::size_t r = 0; r < c.rules.size(); ++r) {
      const PixelRule rule(c.rules[r]);
      const cv::Vec3b x = panels[p];
      EXPECT_EQ(rule.holds_mean(x[0], x[1], x[2]), p == r) << "colour " << p << " rule " << r;
      cv::Mat hsv;
      cv::cvtColor(cv::Mat(1, 1, CV_8UC3, cv::Scalar(x[0], x[1], x[2])), hsv, cv::COLOR_BGR2HSV);
      const cv::Vec3b h = hsv.at<cv::Vec3b>(0, 0);
      EXPECT_EQ(rule.holds(h[0], h[1], h[2], x[0], x[1], x[2]), p == r) << "colour " << p << " rule " << r;
    }
  }
  for (const cv::Vec3b& x : others) {
    for (const ColourRule& r : c.rules) EXPECT_FALSE(PixelRule(r).holds_mean(x[0], x[1], x[2]));
  }
}

TEST(Pipeline, drawn_panels_are_found_with_their_sides_and_tops) {
  const VisionConfig config = default_vision_config();
  const CameraCalibration cal = ideal_calibration({640, 480}, 90.0);
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(190, 200, 205));
  cv::rectangle(img, cv::Rect(100, 150, 30, 250), cv::Scalar(170, 70, 30), cv::FILLED);   // blue, top at row 150
  cv::rectangle(img, cv::Rect(300, 200, 20, 100), cv::Scalar(35, 35, 180), cv::FILLED);   // red, top at 200
  cv::rectangle(img, cv::Rect(300, 190, 20, 10), cv::Scalar(25, 25, 25), cv::FILLED);
  cv::rectangle(img, cv::Rect(500, 180, 40, 150), cv::Scalar(60, 140, 40), cv::FILLED);   // green, top at 180
  PanelPipeline p(config, cal);
  const auto found = p.detect(img);
  ASSERT_EQ(found.size(), 3U);
  EXPECT_EQ(found[0].colour, PanelColour::kBlue);
  EXPECT_EQ(found[0].left_px, 100);
  EXPECT_EQ(found[0].right_px, 130);
  EXPECT_EQ(found[0].top_px, 150);
  EXPECT_EQ(found[0].above_horizon_px, 90);
  EXPECT_EQ(found[0].height_px, 90 + 72);  // 0.4 m below the horizon for every 0.5 m above it
  EXPECT_EQ(found[1].colour, PanelColour::kRed);
  EXPECT_EQ(found[1].top_px, 200);
  EXPECT_EQ(found[2].colour, PanelColour::kGreen);
  EXPECT_EQ(found[2].left_px, 500);
  EXPECT_EQ(found[2].right_px, 540);
  EXPECT_EQ(found[2].top_px, 180);
  // Nothing below the horizon matters (floor reflections, the platform): a blob there is no panel.
  cv::rectangle(img, cv::Rect(200, 300, 40, 60), cv::Scalar(170, 70, 30), cv::FILLED);
  EXPECT_EQ(p.detect(img).size(), 3U);
}

TEST(Pipeline, a_frame_of_the_wrong_size_is_refused) {
  PanelPipeline p(default_vision_config(), ideal_calibration({640, 480}, 90.0));
  EXPECT_THROW((void)p.detect(cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 0))), std::invalid_argument);
  EXPECT_THROW((void)p.detect(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
}

TEST(Pipeline, a_rendered_distorted_image_gives_the_blob_finders_heights) {
  const world::Scenario lab = testing::lab();
  world::Renderer r(lab);
  world::Rng rng(3);
  cv::Mat img;
  const world::Pose pose{1.3, 1.3, 0.785};
  for (int c = 0; c < r.camera_count(); ++c) {
    r.render(pose, c, world::Lighting{}, rng, img);
    PanelPipeline p(testing::lab_config(), testing::calibration_of(r.lens(c)));
    const auto found = p.detect(img);
    const auto reference = testing::pinhole_reference(r.truth(pose, c));
    const auto match = match_to_reference(found, reference);
    ASSERT_EQ(found.size(), reference.size());
    for (std::size_t i = 0; i < reference.size(); ++i) {
      ASSERT_GE(match[i], 0) << "panel " << i << " of camera " << c;
      const PanelDetection& d = found[static_cast<std::size_t>(match[i])];
      EXPECT_NEAR(d.left_px, reference[i].left_px, 1.0);
      EXPECT_NEAR(d.right_px, reference[i].right_px, 1.0);
      EXPECT_NEAR(d.height_px, reference[i].bottom_px - reference[i].top_px, 3.0);
    }
  }
}

TEST(PerceptualVector, panels_fill_the_first_empty_bin_of_their_colour_left_to_right) {
  const VisionConfig config = default_vision_config();
  auto panel = [](PanelColour c, int h) {
    PanelDetection d;
    d.colour = c;
    d.height_px = h;
    return d;
  };
  std::vector<PanelDetection> left{panel(PanelColour::kRed, 10), panel(PanelColour::kBlue, 20), panel(PanelColour::kRed, 11),
                                   panel(PanelColour::kRed, 12), panel(PanelColour::kRed, 13)};
  std::vector<PanelDetection> right{panel(PanelColour::kYellow, 30), panel(PanelColour::kGreen, 40)};
  Eigen::VectorXf v;
  perceptual_vector(config, {left, right}, v);
  ASSERT_EQ(v.size(), 36);
  EXPECT_EQ(v[0], 20.0f);   // blue bin 0
  EXPECT_EQ(v[15], 10.0f);  // red bins 15..17, left to right; the fourth red is dropped
  EXPECT_EQ(v[16], 11.0f);
  EXPECT_EQ(v[17], 12.0f);
  EXPECT_EQ(v[18 + 6], 40.0f);       // second camera: green bin 0 at 6
  EXPECT_EQ(v[18 + 11], 30.0f);      // yellow bin 0 at 11
  EXPECT_EQ(v.sum(), 20.0f + 10 + 11 + 12 + 40 + 30);
}

}  // namespace
}  // namespace wmaze::vision
