// Helpers the camera and vision subcommands share: finding scenario and data files, truth files, errors.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/world/render.hpp"
#include "sim/world/scenario.hpp"
#include "vision/calibration.hpp"
#include "vision/overlay.hpp"

namespace wmaze::app {

// Bad command-line input for the vision commands: printed, exit code 2.
class VisionInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A scenario by name (scenarios/NAME.toml in the working directory or the source tree) or by path.
[[nodiscard]] std::filesystem::path scenario_file(const std::string& name_or_path);
// A file shipped in the source tree (e.g. scenarios/vision/lab.toml), or empty when it is not there.
[[nodiscard]] std::filesystem::path shipped_file(const std::string& relative);

// "X,Y,THETA" (metres, metres, degrees) -> a pose in SI units.
[[nodiscard]] world::Pose parse_pose(const std::string& text);

// The camera's lens as a calibration file would give it (exact for rendered images).
[[nodiscard]] vision::CameraCalibration calibration_of(const world::LensModel& lens);

[[nodiscard]] vision::PanelColour to_vision(world::Colour c);
// The ground truth of one rendered image as JSON, and back as reference boxes in the undistorted image.
[[nodiscard]] nlohmann::json truth_to_json(const std::vector<world::PanelTruth>& truth);
[[nodiscard]] std::vector<vision::ReferencePanel> reference_from_json(const nlohmann::json& panels);

// Runs a command body: VisionInputError, ScenarioError, CalibrationError, VisionConfigError -> stderr, 2;
// io::CameraError (no camera, no permission, a failing camera) -> stderr, 1.
int guarded(const std::function<int()>& body);

}  // namespace wmaze::app
