// Rendered-camera perception: each camera at the robot's pose, drawn where the pipeline reads, then the panels binned.
#include "run/rendered_robot.hpp"

#include <algorithm>

#include "vision/overlay.hpp"
#include "run/vision_app.hpp"

namespace wmaze::app {

RenderedCameraRobot::RenderedCameraRobot(const world::Scenario& scenario, const vision::VisionConfig& config, std::uint64_t seed)
    : world_(scenario, seed), renderer_(scenario), config_(config), rng_(seed) {
  for (int c = 0; c < renderer_.camera_count(); ++c) pipelines_.emplace_back(config_, calibration_of(renderer_.lens(c)));
  found_.resize(pipelines_.size());
  frame_.resize(pipelines_.size());
  size_ = config_.bins_per_camera() * static_cast<int>(pipelines_.size());
}

namespace {
// The pipeline's reads drawn as it makes them: the rows at the horizon, then the ends of the panels found there.
struct DrawOnDemand final : vision::FrameRegions {
  world::Renderer& renderer;
  int camera;
  DrawOnDemand(world::Renderer& r, int c) : renderer(r), camera(c) {}
  void need(const cv::Rect& distorted) override { renderer.draw_region(camera, distorted); }
};
}  // namespace

void RenderedCameraRobot::perceive(Eigen::VectorXf& out) {
  for (std::size_t c = 0; c < pipelines_.size(); ++c) {
    const int camera = static_cast<int>(c);
    renderer_.start_frame(world_.pose(), camera, world::draw_lighting(renderer_.params(), rng_), rng_, frame_[c],
                          pipelines_[c].source_rows());
    DrawOnDemand draw(renderer_, camera);
    found_[c] = pipelines_[c].detect(frame_[c], draw);
    ++frames_;
  }
  vision::perceptual_vector(config_, found_, out);
}

std::vector<cv::Mat> RenderedCameraRobot::annotated_frames() const {
  std::vector<cv::Mat> out;
  for (std::size_t c = 0; c < pipelines_.size(); ++c) {
    if (frame_[c].empty()) continue;
    // The rows the pipeline reads from, all drawn now (perceive() drew only the pixels it needed), the rest black.
    const int rows = std::min(pipelines_[c].source_rows(), frame_[c].rows);
    const cv::Rect top(0, 0, frame_[c].cols, rows);
    renderer_.draw_region(static_cast<int>(c), top);
    cv::Mat shown(frame_[c].size(), frame_[c].type(), cv::Scalar(0, 0, 0));
    frame_[c](top).copyTo(shown(top));
    out.push_back(vision::draw_overlay(pipelines_[c], shown, found_[c]));
  }
  return out;
}

}  // namespace wmaze::app
