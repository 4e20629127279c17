// wmaze vision: panels in camera images (table or JSON, overlay PNGs); `vision calibrate` from chessboards.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "cli/number_options.hpp"
#include "io/camera_source.hpp"
#include "io/dc1394_camera.hpp"
#include "io/file_camera.hpp"
#include "io/image_file.hpp"
#include "io/function_camera.hpp"
#include "io/sim_socket_camera.hpp"
#include "io/stop_signal.hpp"
#include "sim/world/render.hpp"
#include "vision/calibration.hpp"
#include "vision/compare.hpp"
#include "vision/overlay.hpp"
#include "vision/panel_pipeline.hpp"
#include "vision/vision_config.hpp"
#include "run/camera_perception.hpp"
#include "run/progress.hpp"
#include "run/vision_app.hpp"
#include "vision_commands.hpp"

namespace wmaze::app {

namespace fs = std::filesystem;

namespace {

struct VisionOptions {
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
  bool json = false;
  bool no_overlay = false;
};

struct CalibrateOptions {
  std::vector<std::string> images;
  std::string board = "9x6";
  double square_mm = 25.0;
  std::string out;
};

vision::VisionConfig config_for(const std::string& requested) {
  if (!requested.empty()) {
    if (!fs::exists(requested)) throw VisionInputError("--config: no such file: " + requested);
    return vision::load_vision_config(requested);
  }
  const fs::path shipped = shipped_file("scenarios/vision/lab.toml");
  return shipped.empty() ? vision::default_vision_config() : vision::load_vision_config(shipped);
}


std::string fixed(double v, int digits = 1) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string vector_text(const Eigen::VectorXf& v) {
  std::ostringstream s;
  for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? " " : "") << v[i];
  return s.str();
}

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

// Without --config, the rendered scenario's shipped config (scenarios/vision/NAME.toml), else the lab's; the first
// sim:PATH is connected here to ask its scenario.
vision::VisionConfig rig_config(const VisionOptions& o, CameraRig& rig) {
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
  return o.config.empty() ? vision_config_for("", rendered_scenario) : config_for(o.config);
}

// A rendered camera of --scenario at --pose (sim:local): the next of the renderer's cameras.
std::unique_ptr<io::CameraSource> local_camera(const VisionOptions& o, CameraRig& rig,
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

CameraRig open_rig(const VisionOptions& o) {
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

// Grabs one frame from every camera and finds its panels (writing the overlays when asked); false when a source
// has no more frames.
bool detect_frame_set(const VisionOptions& o, CameraRig& rig, int f, std::vector<std::vector<vision::PanelDetection>>& all) {
  cv::Mat frame;
  all.clear();
  for (std::size_t i = 0; i < rig.sources.size(); ++i) {
    if (!rig.sources[i]->grab(frame)) {
      std::cout << rig.sources[i]->describe() << ": no more frames after " << f << '\n';
      return false;
    }
    const cv::Size want = rig.pipelines[i]->image_size();
    if (frame.size() != want) {
      throw VisionInputError(rig.sources[i]->describe() + ": frames are " + std::to_string(frame.cols) + " x " +
                             std::to_string(frame.rows) + " but its calibration is for " + std::to_string(want.width) +
                             " x " + std::to_string(want.height));
    }
    all.push_back(rig.pipelines[i]->detect(frame));
    if (!o.overlay_dir.empty()) {
      fs::create_directories(o.overlay_dir);
      const fs::path p = fs::path(o.overlay_dir) / ("frame" + std::to_string(f) + "_cam" + std::to_string(i) + "_overlay.png");
      cv::imwrite(p.string(), vision::draw_overlay(*rig.pipelines[i], frame, all.back()));
    }
  }
  return true;
}

// Frames from --camera sources: one line per frame set with the panels per camera and the perceptual vector.
int run_cameras(const VisionOptions& o) {
  if (!o.images.empty()) throw VisionInputError("give IMAGE files or --camera sources, not both");
  if (o.frames < 1) throw VisionInputError("--frames: must be at least 1");
  if (o.calibrations.size() > 1 && o.calibrations.size() != o.cameras.size()) {
    throw VisionInputError("--calibration: give one file for all cameras or one per --camera (" + std::to_string(o.cameras.size()) + ")");
  }
  CameraRig rig = open_rig(o);
  const io::StopSignal stop;
  ProgressBar bar("  vision", "frames");
  std::vector<std::vector<vision::PanelDetection>> all;
  for (int f = 0; f < o.frames && !stop.requested(); ++f) {
    bar.update(f, o.frames);
    if (!detect_frame_set(o, rig, f, all)) return 0;
    Eigen::VectorXf v;
    vision::perceptual_vector(rig.config, all, v);
    std::cout << "frame " << f << ':';
    for (std::size_t i = 0; i < all.size(); ++i) std::cout << "  cam" << i << ' ' << all[i].size() << " panel(s)";
    std::cout << "\n   vector: " << vector_text(v) << '\n';
  }
  bar.update(o.frames, o.frames);
  bar.finish();
  if (stop.requested()) std::cout << "stopped (Ctrl-C); cameras released\n";
  return 0;
}

int run_list_cameras() {
  const auto cams = io::list_dc1394_cameras();
  if (cams.empty()) std::cout << "no FireWire camera on the bus\n";
  for (std::size_t i = 0; i < cams.size(); ++i) {
    std::cout << i << "  guid " << std::hex << cams[i].guid << std::dec << "  unit " << cams[i].unit << "  " << cams[i].vendor << ' '
              << cams[i].model << "   (--camera dc1394:" << std::hex << cams[i].guid << std::dec << ")\n";
  }
  return 0;
}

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
  Eigen::VectorXf combined;                   // the perceptual vector of all images, in the order given
  std::optional<Eigen::VectorXf> truth_vector;  // the truth's, when it has one of the same size
};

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

// The calibration of image i: --calibration, the .yml beside it, or --fov's ideal lens.
void calibrate_input(const VisionOptions& o, std::size_t i, ImageInput& in) {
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
    in.calibration_name = "ideal " + fixed(o.fov_deg, 0) + " deg pinhole";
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

std::vector<ImageInput> read_inputs(const VisionOptions& o) {
  std::vector<ImageInput> inputs(o.images.size());
  for (std::size_t i = 0; i < o.images.size(); ++i) {
    inputs[i].path = o.images[i];
    inputs[i].frame = io::read_image(o.images[i]);
    calibrate_input(o, i, inputs[i]);
  }
  return inputs;
}

ImageResult analyse_image(const VisionOptions& o, const vision::VisionConfig& config, const ImageInput& in,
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
    if (!cv::imwrite(r.overlay, vision::draw_overlay(pipeline, in.frame, r.found, r.reference))) {
      throw VisionInputError("cannot write " + r.overlay);
    }
  }
  vision::perceptual_vector(config, {r.found}, r.vector);
  return r;
}

VisionResult analyse(const VisionOptions& o, const vision::VisionConfig& config, const std::vector<ImageInput>& inputs,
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

std::vector<float> floats(const Eigen::VectorXf& v) { return {v.data(), v.data() + v.size()}; }

nlohmann::json vision_json(const VisionResult& v) {
  nlohmann::json images = nlohmann::json::array();
  for (const ImageResult& r : v.images) {
    nlohmann::json panels = nlohmann::json::array();
    for (const auto& d : r.found) {
      panels.push_back({{"colour", std::string(vision::colour_name(d.colour))}, {"left_px", d.left_px}, {"right_px", d.right_px},
                        {"top_px", d.top_px}, {"above_horizon_px", d.above_horizon_px}, {"height_px", d.height_px}});
    }
    images.push_back({{"image", r.input->path}, {"calibration", r.input->calibration_name}, {"panels", panels},
                      {"perceptual_vector", floats(r.vector)}, {"overlay", r.overlay}});
  }
  nlohmann::json j{{"images", images}, {"perceptual_vector", floats(v.combined)}};
  if (v.truth_vector) j["truth_vector"] = floats(*v.truth_vector);
  return j;
}

std::string panel_row(const vision::PanelDetection& d) {
  std::ostringstream s;
  s << "   " << std::left << std::setw(7) << vision::colour_name(d.colour) << std::right << std::setw(6) << d.left_px
    << std::setw(6) << d.right_px << std::setw(5) << d.top_px << std::setw(7) << d.height_px;
  return s.str();
}

// One image's table: each truth panel with the detection it matched, then the detections the truth does not have.
void print_image(const ImageResult& r) {
  const ImageInput& in = *r.input;
  std::cout << in.path << " (" << in.frame.cols << " x " << in.frame.rows << ", calibration " << in.calibration_name
            << "): " << r.found.size() << " panel(s)\n";
  std::cout << "   colour   left right  top height";
  if (!r.reference.empty()) std::cout << " | truth: left  right   top height  error";
  std::cout << '\n';
  std::vector<bool> matched(r.found.size(), false);
  for (std::size_t k = 0; k < r.reference.size(); ++k) {
    const vision::ReferencePanel& ref = r.reference[k];
    const int d = r.match[k];
    if (d >= 0) {
      matched[static_cast<std::size_t>(d)] = true;
      std::cout << panel_row(r.found[static_cast<std::size_t>(d)]);
    } else {
      std::cout << "   " << std::left << std::setw(7) << vision::colour_name(ref.colour) << std::right << std::setw(24) << "(missed)";
    }
    const double h = ref.bottom_px - ref.top_px;
    std::cout << " | " << std::setw(12) << fixed(ref.left_px) << std::setw(7) << fixed(ref.right_px) << std::setw(6)
              << fixed(ref.top_px, 0) << std::setw(7) << fixed(h, 0);
    if (d >= 0) std::cout << std::setw(7) << std::showpos << r.found[static_cast<std::size_t>(d)].height_px - h << std::noshowpos;
    std::cout << '\n';
  }
  for (std::size_t d = 0; d < r.found.size(); ++d) {
    if (matched[d]) continue;
    std::cout << panel_row(r.found[d]) << (r.reference.empty() ? "" : " | (no such panel in the truth)") << '\n';
  }
  std::cout << "   vector: " << vector_text(r.vector) << '\n';
  if (!r.overlay.empty()) std::cout << "   overlay: " << r.overlay << '\n';
}

void print_vision(const VisionResult& v) {
  for (const ImageResult& r : v.images) print_image(r);
  if (v.images.size() <= 1) return;
  std::cout << "perceptual vector (" << v.combined.size() << "-D, cameras in the order given):\n   " << vector_text(v.combined) << '\n';
  if (v.truth_vector) {
    std::cout << "ground truth (blob finder, no noise):\n   " << vector_text(*v.truth_vector) << '\n';
    std::cout << "largest bin difference: " << (v.combined - *v.truth_vector).cwiseAbs().maxCoeff() << " px\n";
  }
}

// Image files: read and check them all, find the panels, then print the tables or the JSON.
int run_vision(const VisionOptions& o) {
  if (!o.cameras.empty()) return run_cameras(o);
  if (o.images.empty()) throw VisionInputError("give at least one IMAGE or --camera SOURCE (or a subcommand: calibrate, cameras)");
  if (o.calibrations.size() > 1 && o.calibrations.size() != o.images.size()) {
    throw VisionInputError("--calibration: give one file for all images or one per image (" + std::to_string(o.images.size()) + ")");
  }
  const vision::VisionConfig config = config_for(o.config);
  const nlohmann::json truth = read_truth(o.truth);
  const std::vector<ImageInput> inputs = read_inputs(o);  // bad input stops the run before any output is written
  const VisionResult result = analyse(o, config, inputs, truth);
  if (o.json) {
    std::cout << vision_json(result).dump(2) << '\n';
  } else {
    print_vision(result);
  }
  return 0;
}

int run_calibrate(const CalibrateOptions& o) {
  int cols = 0, rows = 0;
  char x = 0;
  std::istringstream in(o.board);
  if (!(in >> cols >> x >> rows) || x != 'x' || cols < 2 || rows < 2 || !in.eof()) {
    throw VisionInputError("--board: \"" + o.board + "\" is not COLSxROWS of inner corners, e.g. 9x6");
  }
  if (!(o.square_mm > 0.0)) throw VisionInputError("--square-mm: must be positive");
  if (fs::exists(o.out)) throw VisionInputError("--out: " + o.out + " exists (nothing written)");
  std::vector<cv::Mat> images;
  for (const std::string& p : o.images) images.push_back(io::read_image(p));
  const vision::CalibrationRun r = vision::calibrate_from_chessboards(images, {cols, rows, o.square_mm / 1000.0});
  for (int i : r.rejected) std::cout << o.images[static_cast<std::size_t>(i)] << ": no chessboard found, not used\n";
  vision::save_calibration(o.out, r.calibration);
  const auto& k = r.calibration.camera_matrix;
  const auto& d = r.calibration.distortion;
  std::cout << "calibrated from " << r.used.size() << " image(s): rms reprojection error " << fixed(r.calibration.rms_px, 3) << " px\n"
            << "   fx " << fixed(k(0, 0), 2) << "  fy " << fixed(k(1, 1), 2) << "  cx " << fixed(k(0, 2), 2) << "  cy " << fixed(k(1, 2), 2) << '\n'
            << "   k1 " << fixed(d[0], 4) << "  k2 " << fixed(d[1], 4) << "  p1 " << fixed(d[2], 5) << "  p2 " << fixed(d[3], 5)
            << "  k3 " << fixed(d[4], 4) << '\n'
            << "wrote " << o.out << '\n';
  return 0;
}

}  // namespace

void add_vision_command(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<VisionOptions>();
  CLI::App* cmd = app.add_subcommand("vision", "Find the coloured panels in camera images: a table (or --json) and an overlay PNG per image");
  cmd->add_option("images", o->images,
                  "Images (PNG, JPEG...), 1 x 2 to 8192 x 8192 px (PNG and JPEG sizes are checked before decoding); with "
                  "several, the perceptual vector concatenates them in this order");
  cmd->add_option("--calibration", o->calibrations,
                  "Calibration file(s) (OpenCV YAML/JSON): one for all images or one per image; default IMAGE.yml beside each image");
  cmd->add_option("--fov", o->fov_deg, "Without a calibration: an ideal pinhole with this horizontal field of view (degrees)")
      ->check(cli::range({0.0, 180.0, true, true}));
  cmd->add_option("--config", o->config,
                  "Vision config (TOML); default scenarios/vision/lab.toml (with --camera sim:..., the rendered scenario's "
                  "scenarios/vision/NAME.toml when there is one)");
  cmd->add_option("--truth", o->truth, "Ground truth from `wmaze render` (truth.json): print and draw it beside the panels found");
  cmd->add_option("--overlay-dir", o->overlay_dir, "Where the IMAGE_overlay.png files go (default: beside each image)");
  cmd->add_flag("--no-overlay", o->no_overlay, "Write no overlay images");
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->add_option("--camera", o->cameras,
                  "Camera source instead of IMAGEs (repeat for a pair): dc1394[:GUID|:INDEX], files:DIR, files:VIDEO, sim:local "
                  "(rendered in-process) or sim:PATH (wmaze-sim's camera socket; each repeat takes its next camera)");
  cmd->add_option("--frames", o->frames, "With --camera: frames to process (Ctrl-C stops early)")
      ->check(cli::range(1, 100000000))
      ->capture_default_str();
  cmd->add_option("--scenario", o->scenario, "With --camera sim:local: the scenario rendered")->capture_default_str();
  cmd->add_option("--pose", o->pose, "With --camera sim:local: pose X,Y,THETA (m, m, deg)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "With --camera sim:local: lighting and noise seed")->capture_default_str();
  cmd->callback([o, cmd, &run] {
    if (!cmd->get_subcommands().empty()) return;
    run = [o] { return guarded([o] { return run_vision(*o); }); };
  });

  auto c = std::make_shared<CalibrateOptions>();
  CLI::App* cal = cmd->add_subcommand("calibrate", "Calibrate a camera from chessboard images (cv::calibrateCamera): writes the calibration file");
  cal->add_option("images", c->images, "Chessboard images from the camera")->required();
  cal->add_option("--board", c->board, "Inner corners COLSxROWS")->capture_default_str();
  cal->add_option("--square-mm", c->square_mm, "Side of a square in millimetres")
      ->check(cli::range({0.0, 10000.0, true, false}))
      ->capture_default_str();
  cal->add_option("--out", c->out, "Calibration file to write (.yml or .json)")->required();
  cal->callback([c, &run] { run = [c] { return guarded([c] { return run_calibrate(*c); }); }; });

  CLI::App* list = cmd->add_subcommand("cameras", "List the FireWire cameras on the bus (libdc1394)");
  list->callback([&run] { run = [] { return guarded([] { return run_list_cameras(); }); }; });
}

}  // namespace wmaze::app
