// wmaze vision's computation: image files against their truth, frames from camera sources.
#include "vision_analysis.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "codecs/codecs.hpp"
#include "io/dc1394_camera.hpp"
#include "io/file_camera.hpp"
#include "io/function_camera.hpp"
#include "io/image_file.hpp"
#include "vision/overlay.hpp"
#include "camera_perception.hpp"
#include "vision_app.hpp"

namespace wmaze::app {

namespace fs = std::filesystem;

namespace {

std::string degrees_text(double deg) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", deg);
  return buf;
}

// The calibration of image i: --calibration, the .yml beside it, or --fov's ideal lens.
void calibrate_input(const VisionRequest& o, std::size_t i, ImageInput& in) {
  std::string cal;
  if (!o.calibrations.empty()) {
    cal = o.calibrations.size() == 1 ? o.calibrations[0] : o.calibrations[i];
  } else if (fs::path side = fs::path(in.path).replace_extension(".yml"); fs::exists(side)) {
    cal = side.string();
  }
  if (!cal.empty()) {
    in.calibration = vision::load_calibration(cal);
    in.calibration_name = cal;
  } else if (o.fov_deg > 0.0) {
    in.calibration = vision::ideal_calibration(in.frame.size(), o.fov_deg);
    in.calibration_name = "ideal " + degrees_text(o.fov_deg) + " deg pinhole";
  } else {
    throw VisionInputError(in.path + ": no calibration (no " + fs::path(in.path).replace_extension(".yml").string() +
                           "): give --calibration FILE (wmaze vision calibrate makes one) or --fov DEG for an ideal lens");
  }
  if (in.calibration.image_size != in.frame.size()) {
    throw VisionInputError(in.path + ": " + std::to_string(in.frame.cols) + " x " + std::to_string(in.frame.rows) +
                           " but its calibration " + in.calibration_name + " is for " +
                           std::to_string(in.calibration.image_size.width) + " x " +
                           std::to_string(in.calibration.image_size.height));
  }
}

ImageResult analyse_image(const VisionRequest& o, const vision::VisionConfig& config, const ImageInput& in,
                          const nlohmann::json& truth) {
  ImageResult r;
  r.input = &in;
  vision::PanelPipeline pipeline(config, in.calibration);
  r.found = pipeline.detect(in.frame);
  if (!truth.is_null()) {
    const std::string name = fs::path(in.path).filename().string();
    for (const auto& cam : truth.at("cameras")) {
      if (cam.at("image").get<std::string>() == name) r.reference = reference_from_json(cam.at("panels"));
    }
  }
  r.match = vision::match_to_reference(r.found, r.reference);
  if (!o.no_overlay) {
    fs::path dir = o.overlay_dir.empty() ? fs::path(in.path).parent_path() : fs::path(o.overlay_dir);
    if (!dir.empty()) fs::create_directories(dir);
    r.overlay = (dir / (fs::path(in.path).stem().string() + "_overlay.png")).string();
    if (!codecs::imwrite(r.overlay, vision::draw_overlay(pipeline, in.frame, r.found, r.reference))) {
      throw VisionInputError("cannot write " + r.overlay);
    }
  }
  vision::perceptual_vector(config, {r.found}, r.vector);
  return r;
}

// Without --config, the rendered scenario's shipped config (scenarios/vision/NAME.toml), else the lab's; the first
// sim:PATH is connected here to ask its scenario.
vision::VisionConfig rig_config(const VisionRequest& o, CameraRig& rig) {
  std::string rendered_scenario = "lab";
  for (const std::string& c : o.cameras) {
    if (c == "sim:local") {
      rendered_scenario = o.scenario;
      break;
    }
    if (c.rfind("sim:", 0) == 0 && c.size() > 4) {
      auto link = std::make_shared<io::SimImageLink>(c);
      rendered_scenario = link->scenario();
      rig.links[c.substr(4)] = std::move(link);
      break;
    }
  }
  return vision_config_for(o.config, rendered_scenario, "--config");
}

// A rendered camera of --scenario at --pose (sim:local): the next of the renderer's cameras.
std::unique_ptr<io::CameraSource> local_camera(const VisionRequest& o, CameraRig& rig,
                                               std::optional<vision::CameraCalibration>& cal) {
  if (!rig.renderer) rig.renderer = std::make_shared<world::Renderer>(world::load_scenario(scenario_file(o.scenario)));
  const int cam = rig.local_cameras++;
  if (cam >= rig.renderer->camera_count()) {
    throw VisionInputError("--camera sim:local: the scenario has only " + std::to_string(rig.renderer->camera_count()) + " camera(s)");
  }
  const world::Pose pose = parse_pose(o.pose);
  auto rng = std::make_shared<world::Rng>(o.seed + static_cast<std::uint64_t>(cam));
  if (!cal) cal = calibration_of(rig.renderer->lens(cam));
  return std::make_unique<io::FunctionCamera>(
      "rendered camera " + std::to_string(cam) + " of " + o.scenario, [renderer = rig.renderer, rng, pose, cam](cv::Mat& out) {
        renderer->render(pose, cam, world::draw_lighting(renderer->params(), *rng), *rng, out);
        return true;
      });
}

}  // namespace

nlohmann::json read_truth(const std::string& file) {
  if (file.empty()) return nullptr;
  std::ifstream in(file);
  if (!in) throw VisionInputError("--truth: cannot read " + file);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw VisionInputError("--truth: " + file + ": not JSON: " + e.what());
  }
}

std::vector<ImageInput> read_inputs(const VisionRequest& o) {
  std::vector<ImageInput> inputs(o.images.size());
  for (std::size_t i = 0; i < o.images.size(); ++i) {
    inputs[i].path = o.images[i];
    inputs[i].frame = io::read_image(o.images[i]);
    calibrate_input(o, i, inputs[i]);
  }
  return inputs;
}

VisionResult analyse(const VisionRequest& o, const vision::VisionConfig& config, const std::vector<ImageInput>& inputs,
                     const nlohmann::json& truth) {
  VisionResult v;
  std::vector<std::vector<vision::PanelDetection>> all;
  for (const ImageInput& in : inputs) {
    v.images.push_back(analyse_image(o, config, in, truth));
    all.push_back(v.images.back().found);
  }
  vision::perceptual_vector(config, all, v.combined);
  if (!truth.is_null() && truth.contains("perceptual_vector") && inputs.size() == truth.at("cameras").size()) {
    const auto tv = truth.at("perceptual_vector").get<std::vector<float>>();
    Eigen::VectorXf t = Eigen::Map<const Eigen::VectorXf>(tv.data(), static_cast<Eigen::Index>(tv.size()));
    if (t.size() == v.combined.size()) v.truth_vector = std::move(t);
  }
  return v;
}

CameraRig open_rig(const VisionRequest& o) {
  CameraRig rig;
  rig.config = rig_config(o, rig);
  for (std::size_t i = 0; i < o.cameras.size(); ++i) {
    io::CameraSpec spec;
    try {
      spec = io::parse_camera_spec(o.cameras[i]);
    } catch (const io::CameraError& e) {
      throw VisionInputError(e.what());
    }
    std::optional<vision::CameraCalibration> cal;
    if (!o.calibrations.empty()) cal = vision::load_calibration(o.calibrations.size() == 1 ? o.calibrations[0] : o.calibrations[i]);
    if (std::unique_ptr<io::CameraSource> camera = io::open_camera(spec)) {
      rig.sources.push_back(std::move(camera));
    } else if (spec.argument != "local") {
      // wmaze-sim's socket: each --camera sim:PATH takes the next camera of that simulator.
      auto& link = rig.links[spec.argument];
      if (!link) link = std::make_shared<io::SimImageLink>(o.cameras[i]);
      const int cam = rig.link_cameras[spec.argument]++;
      rig.sources.push_back(std::make_unique<io::SimSocketCamera>(link, cam));
      if (!cal) cal = calibration_of(link->cameras()[static_cast<std::size_t>(cam)]);
    } else {
      rig.sources.push_back(local_camera(o, rig, cal));
    }
    if (!cal) throw VisionInputError("--camera " + o.cameras[i] + ": give --calibration FILE for it (wmaze vision calibrate makes one)");
    rig.pipelines.push_back(std::make_unique<vision::PanelPipeline>(rig.config, *cal));
  }
  return rig;
}

std::optional<FrameSetResult> next_frame_set(const VisionRequest& o, CameraRig& rig, int f, std::string& ended) {
  FrameSetResult set;
  set.frame = f;
  cv::Mat frame;
  for (std::size_t i = 0; i < rig.sources.size(); ++i) {
    if (!rig.sources[i]->grab(frame)) {
      ended = rig.sources[i]->describe();
      return std::nullopt;
    }
    const cv::Size want = rig.pipelines[i]->image_size();
    if (frame.size() != want) {
      throw VisionInputError(rig.sources[i]->describe() + ": frames are " + std::to_string(frame.cols) + " x " +
                             std::to_string(frame.rows) + " but its calibration is for " + std::to_string(want.width) +
                             " x " + std::to_string(want.height));
    }
    set.panels.push_back(rig.pipelines[i]->detect(frame));
    if (!o.overlay_dir.empty()) {
      fs::create_directories(o.overlay_dir);
      const fs::path p = fs::path(o.overlay_dir) / ("frame" + std::to_string(f) + "_cam" + std::to_string(i) + "_overlay.png");
      if (!codecs::imwrite(p.string(), vision::draw_overlay(*rig.pipelines[i], frame, set.panels.back()))) {
        throw VisionInputError("cannot write " + p.string());
      }
    }
  }
  vision::perceptual_vector(rig.config, set.panels, set.vector);
  return set;
}

}  // namespace wmaze::app
