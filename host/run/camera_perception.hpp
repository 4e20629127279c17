// app::PipelinePerception: perceptual vectors from camera sources through the §3.4 panel pipeline (one frame per
// camera per perception), for any Robot that perceives through cameras (PioneerRobot with --vision).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/camera_source.hpp"
#include "io/sim_socket_camera.hpp"
#include "vision/calibration.hpp"
#include "vision/panel_pipeline.hpp"
#include "vision/vision_config.hpp"

namespace wmaze::app {

class PipelinePerception {
 public:
  // One calibration per source, in the order the vector concatenates them. Throws VisionInputError when the
  // counts differ.
  PipelinePerception(const vision::VisionConfig& config, std::vector<std::unique_ptr<io::CameraSource>> sources,
                     const std::vector<vision::CameraCalibration>& calibrations);

  // Grabs one frame from each source, finds the panels, bins them. Throws io::CameraError.
  std::vector<float> perceive();
  [[nodiscard]] int size() const { return config_.bins_per_camera() * static_cast<int>(sources_.size()); }
  [[nodiscard]] std::uint64_t perceptions() const { return perceptions_; }
  // The panels of the latest perception, per camera.
  [[nodiscard]] const std::vector<std::vector<vision::PanelDetection>>& panels() const { return found_; }
  [[nodiscard]] const vision::VisionConfig& config() const { return config_; }

 private:
  vision::VisionConfig config_;
  std::vector<std::unique_ptr<io::CameraSource>> sources_;
  std::vector<vision::PanelPipeline> pipelines_;
  std::vector<std::vector<vision::PanelDetection>> found_;
  cv::Mat frame_;
  std::uint64_t perceptions_ = 0;
};

// The simulator's camera as a calibration file would give it (exact: the renderer's own lens).
[[nodiscard]] vision::CameraCalibration calibration_of(const io::SimCameraModel& camera);

// Every camera of wmaze-sim's socket `spec` (sim:PATH), with its exact calibration. When expected_scenario is
// not empty the simulator must be rendering that scenario, and the vector must have expected_size entries
// (> 0): otherwise VisionInputError. Throws io::CameraError when the socket fails.
[[nodiscard]] std::unique_ptr<PipelinePerception> sim_socket_perception(const std::string& spec, const vision::VisionConfig& config,
                                                                        const std::string& expected_scenario = {},
                                                                        int expected_size = 0);

// The vision config: `requested` if given, else scenarios/vision/SCENARIO.toml when shipped, else
// scenarios/vision/lab.toml, else the built-in defaults. Throws VisionInputError (naming `option`, the command's
// option that gave `requested`) / VisionConfigError.
[[nodiscard]] vision::VisionConfig vision_config_for(const std::string& requested, const std::string& scenario_name,
                                                     const std::string& option = "--vision-config");

}  // namespace wmaze::app
