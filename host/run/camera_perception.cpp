// PipelinePerception: grab -> PanelPipeline::detect -> perceptual_vector, per perception; the wmaze-sim wiring.
#include "run/camera_perception.hpp"

#include <filesystem>

#include "run/vision_app.hpp"

namespace wmaze::app {

PipelinePerception::PipelinePerception(const vision::VisionConfig& config, std::vector<std::unique_ptr<io::CameraSource>> sources,
                                       const std::vector<vision::CameraCalibration>& calibrations)
    : config_(config), sources_(std::move(sources)) {
  if (calibrations.size() != sources_.size()) {
    throw VisionInputError(std::to_string(sources_.size()) + " camera(s) but " + std::to_string(calibrations.size()) + " calibration(s)");
  }
  for (const vision::CameraCalibration& c : calibrations) pipelines_.emplace_back(config_, c);
  found_.resize(sources_.size());
}

std::vector<float> PipelinePerception::perceive() {
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    if (!sources_[i]->grab(frame_)) throw io::CameraError(sources_[i]->describe() + ": no more frames");
    if (frame_.size() != pipelines_[i].image_size()) {
      throw io::CameraError(sources_[i]->describe() + ": a " + std::to_string(frame_.cols) + " x " + std::to_string(frame_.rows) +
                            " frame, but its calibration is for " + std::to_string(pipelines_[i].image_size().width) + " x " +
                            std::to_string(pipelines_[i].image_size().height));
    }
    found_[i] = pipelines_[i].detect(frame_);
  }
  Eigen::VectorXf v;
  vision::perceptual_vector(config_, found_, v);
  ++perceptions_;
  return {v.data(), v.data() + v.size()};
}

vision::CameraCalibration calibration_of(const io::SimCameraModel& camera) {
  vision::CameraCalibration c;
  c.image_size = camera.image_size;
  c.camera_matrix = camera.camera_matrix;
  c.distortion = camera.distortion;
  return c;
}

std::unique_ptr<PipelinePerception> sim_socket_perception(const std::string& spec, const vision::VisionConfig& config,
                                                          const std::string& expected_scenario, int expected_size) {
  auto link = std::make_shared<io::SimImageLink>(spec);
  if (!expected_scenario.empty() && link->scenario() != expected_scenario) {
    throw VisionInputError("--camera " + spec + ": wmaze-sim renders scenario \"" + link->scenario() + "\", the run's scenario is \"" +
                           expected_scenario + "\"");
  }
  std::vector<std::unique_ptr<io::CameraSource>> sources;
  std::vector<vision::CameraCalibration> calibrations;
  for (std::size_t c = 0; c < link->cameras().size(); ++c) {
    sources.push_back(std::make_unique<io::SimSocketCamera>(link, static_cast<int>(c)));
    calibrations.push_back(calibration_of(link->cameras()[c]));
  }
  auto p = std::make_unique<PipelinePerception>(config, std::move(sources), calibrations);
  if (expected_size > 0 && p->size() != expected_size) {
    throw VisionInputError("--camera " + spec + ": " + std::to_string(link->cameras().size()) + " camera(s) x " +
                           std::to_string(config.bins_per_camera()) + " bins (" + config.source + ") = " + std::to_string(p->size()) +
                           " values, but the scenario's perceptual vector has " + std::to_string(expected_size));
  }
  return p;
}

vision::VisionConfig vision_config_for(const std::string& requested, const std::string& scenario_name,
                                       const std::string& option) {
  if (!requested.empty()) {
    if (!std::filesystem::exists(requested)) throw VisionInputError(option + ": no such file: " + requested);
    return vision::load_vision_config(requested);
  }
  for (const std::string& name : {scenario_name, std::string("lab")}) {
    const std::filesystem::path shipped = shipped_file("scenarios/vision/" + name + ".toml");
    if (!shipped.empty()) return vision::load_vision_config(shipped);
  }
  return vision::default_vision_config();
}

}  // namespace wmaze::app
