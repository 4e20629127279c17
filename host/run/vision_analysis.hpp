// What `wmaze vision` computes, apart from how it is printed: the panels found in image files (against a
// ground truth when there is one) and in frames from camera sources (FireWire, files, wmaze-sim, rendered).
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/camera_source.hpp"
#include "io/sim_socket_camera.hpp"
#include "sim/world/render.hpp"
#include "vision/calibration.hpp"
#include "vision/compare.hpp"
#include "vision/panel_pipeline.hpp"
#include "vision/vision_config.hpp"

namespace wmaze::app {

// The inputs of one `wmaze vision` run (its command-line options but the output format).
struct VisionRequest {
  std::vector<std::string> images;
  std::vector<std::string> cameras;
  int frames = 1;
  std::string scenario = "lab";
  std::string pose = "1.3,1.3,45";
  std::uint64_t seed = 1;
  std::vector<std::string> calibrations;
  std::string config;
  std::string truth;
  std::string overlay_dir;
  double fov_deg = 0.0;
  bool no_overlay = false;
};

// ---- Image files -------------------------------------------------------------------------------------------

// One image, read and checked before anything is written: the frame and its lens.
struct ImageInput {
  std::string path;
  cv::Mat frame;
  vision::CameraCalibration calibration;
  std::string calibration_name;
};

// What the pipeline found in one image, against the truth when there is one.
struct ImageResult {
  const ImageInput* input = nullptr;
  std::vector<vision::PanelDetection> found;
  std::vector<vision::ReferencePanel> reference;  // the truth's panels of this image (empty: none)
  std::vector<int> match;                         // per reference panel, the detection it matched (-1: missed)
  Eigen::VectorXf vector;
  std::string overlay;  // the overlay PNG written, or empty
};

struct VisionResult {
  std::vector<ImageResult> images;
  Eigen::VectorXf combined;                     // the perceptual vector of all images, in the order given
  std::optional<Eigen::VectorXf> truth_vector;  // the truth's, when it has one of the same size
};

// --truth FILE as JSON (null without one). VisionInputError when it cannot be read or parsed.
[[nodiscard]] nlohmann::json read_truth(const std::string& file);
// Every image read and given its calibration (--calibration, IMAGE.yml beside it, or --fov's ideal lens), all
// checked before anything is written. VisionInputError names the image and what is wrong.
[[nodiscard]] std::vector<ImageInput> read_inputs(const VisionRequest& r);
// The panels of each image, matched to the truth, the overlays written (unless --no-overlay).
[[nodiscard]] VisionResult analyse(const VisionRequest& r, const vision::VisionConfig& config,
                                   const std::vector<ImageInput>& inputs, const nlohmann::json& truth);

// ---- Camera sources -----------------------------------------------------------------------------------------

// The --camera sources opened, each with the pipeline of its lens.
struct CameraRig {
  vision::VisionConfig config;
  std::vector<std::unique_ptr<io::CameraSource>> sources;
  std::vector<std::unique_ptr<vision::PanelPipeline>> pipelines;
  std::map<std::string, std::shared_ptr<io::SimImageLink>> links;  // sim:PATH, one connection per simulator
  std::map<std::string, int> link_cameras;                         // cameras taken from each so far
  std::shared_ptr<world::Renderer> renderer;                       // for sim:local, shared by its cameras
  int local_cameras = 0;
};

// Opens every --camera source with its calibration. VisionInputError for a bad spec, a missing calibration,
// a scenario with too few cameras; io::CameraError for a camera that cannot be opened.
[[nodiscard]] CameraRig open_rig(const VisionRequest& r);

// One frame from every camera: the panels per camera and the perceptual vector of them all.
struct FrameSetResult {
  int frame = 0;
  std::vector<std::vector<vision::PanelDetection>> panels;  // per camera
  Eigen::VectorXf vector;
};

// Grabs frame `f` from every camera and finds its panels (writing the overlays under --overlay-dir when given).
// nullopt when a source has no more frames; `ended` then names it.
[[nodiscard]] std::optional<FrameSetResult> next_frame_set(const VisionRequest& r, CameraRig& rig, int f,
                                                          std::string& ended);

}  // namespace wmaze::app
