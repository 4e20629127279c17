// Rendered-camera perception: render each camera at the robot's pose, run the pipeline, bin the panels.
#include "run/rendered_robot.hpp"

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

void RenderedCameraRobot::perceive(Eigen::VectorXf& out) {
  for (std::size_t c = 0; c < pipelines_.size(); ++c) {
    // Only the rows the pipeline's top half is made from are rendered.
    renderer_.render(world_.pose(), static_cast<int>(c), world::draw_lighting(renderer_.params(), rng_), rng_, frame_[c],
                     pipelines_[c].source_rows());
    found_[c] = pipelines_[c].detect(frame_[c]);
    ++frames_;
  }
  vision::perceptual_vector(config_, found_, out);
}

std::vector<cv::Mat> RenderedCameraRobot::annotated_frames() const {
  std::vector<cv::Mat> out;
  for (std::size_t c = 0; c < pipelines_.size(); ++c) {
    if (!frame_[c].empty()) out.push_back(vision::draw_overlay(pipelines_[c], frame_[c], found_[c]));
  }
  return out;
}

}  // namespace wmaze::app
