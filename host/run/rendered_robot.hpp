// The simulated robot with real-camera perception: the same world and motion as SimRobot, but each
// perceptual vector comes from rendered camera images through the vision pipeline instead of the blob finder.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "experiment/robot.hpp"
#include "sim/world/render.hpp"
#include "sim/world/world.hpp"
#include "vision/panel_pipeline.hpp"
#include "vision/vision_config.hpp"
#include "view/camera_frames.hpp"

namespace wmaze::app {

class RenderedCameraRobot final : public experiment::Robot, public view::CameraFrames {
 public:
  // seed drives the lighting and sensor noise of every frame (the world itself adds no blob noise).
  RenderedCameraRobot(const world::Scenario& scenario, const vision::VisionConfig& config, std::uint64_t seed);

  [[nodiscard]] int perception_size() const override { return size_; }
  void perceive(Eigen::VectorXf& out) override;
  experiment::StepOutcome act(int action) override {
    const world::StepResult r = world_.step(action);
    return {r.obstacle, r.goal};
  }
  void start_episode(const experiment::Pose& start) override { world_.place({start.x_m, start.y_m, start.heading_rad}); }
  [[nodiscard]] experiment::Pose pose() const override {
    const world::Pose& p = world_.pose();
    return {p.x_m, p.y_m, p.heading_rad};
  }
  [[nodiscard]] std::int64_t frames() const { return frames_; }
  // The last images, each with its panels (vision::draw_overlay). Only what the pipeline read is drawn: the
  // rows at the horizon and the ends of the panels; the rest is black.
  [[nodiscard]] std::vector<cv::Mat> annotated_frames() const override;

 private:
  world::World world_;
  // mutable: annotated_frames() draws the rest of the top half of the last frames for the view (the pixels
  // perceive() did not need; no random numbers are drawn, so the run is the same watched or not).
  mutable world::Renderer renderer_;
  vision::VisionConfig config_;
  std::vector<vision::PanelPipeline> pipelines_;
  std::vector<std::vector<vision::PanelDetection>> found_;
  world::Rng rng_;
  mutable std::vector<cv::Mat> frame_;  // the last image of each camera
  int size_ = 0;
  std::int64_t frames_ = 0;
};

}  // namespace wmaze::app
