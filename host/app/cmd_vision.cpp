// wmaze vision: panels in camera images (table or JSON, overlay PNGs); `vision calibrate` from chessboards.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli/number_options.hpp"
#include "io/dc1394_camera.hpp"
#include "io/image_file.hpp"
#include "io/stop_signal.hpp"
#include "vision/calibration.hpp"
#include "run/progress.hpp"
#include "run/camera_perception.hpp"
#include "run/vision_analysis.hpp"
#include "run/vision_app.hpp"
#include "vision_commands.hpp"

namespace wmaze::app {

namespace fs = std::filesystem;

namespace {

struct VisionOptions {
  VisionRequest request;
  bool json = false;
};

struct CalibrateOptions {
  std::vector<std::string> images;
  std::string board = "9x6";
  double square_mm = 25.0;
  std::string out;
};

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

std::vector<float> floats(const Eigen::VectorXf& v) { return {v.data(), v.data() + v.size()}; }

nlohmann::json panels_json(const std::vector<vision::PanelDetection>& found) {
  nlohmann::json panels = nlohmann::json::array();
  for (const auto& d : found) {
    panels.push_back({{"colour", std::string(vision::colour_name(d.colour))}, {"left_px", d.left_px}, {"right_px", d.right_px},
                      {"top_px", d.top_px}, {"above_horizon_px", d.above_horizon_px}, {"height_px", d.height_px}});
  }
  return panels;
}

nlohmann::json frame_set_json(const FrameSetResult& set) {
  nlohmann::json cameras = nlohmann::json::array();
  for (const auto& found : set.panels) cameras.push_back({{"panels", panels_json(found)}});
  return {{"frame", set.frame}, {"cameras", cameras}, {"perceptual_vector", floats(set.vector)}};
}

void print_frame_set(const FrameSetResult& set) {
  std::cout << "frame " << set.frame << ':';
  for (std::size_t i = 0; i < set.panels.size(); ++i) std::cout << "  cam" << i << ' ' << set.panels[i].size() << " panel(s)";
  std::cout << "\n   vector: " << vector_text(set.vector) << '\n';
}

// Frames from --camera sources: one line per frame set with the panels per camera and the perceptual vector, as
// each comes (a camera is a stream); with --json one document at the end, {"frames": [...], "ended": ...}.
int run_cameras(const VisionOptions& o) {
  const VisionRequest& r = o.request;
  if (!r.images.empty()) throw VisionInputError("give IMAGE files or --camera sources, not both");
  if (r.frames < 1) throw VisionInputError("--frames: must be at least 1");
  if (r.calibrations.size() > 1 && r.calibrations.size() != r.cameras.size()) {
    throw VisionInputError("--calibration: give one file for all cameras or one per --camera (" + std::to_string(r.cameras.size()) + ")");
  }
  CameraRig rig = open_rig(r);
  const io::StopSignal stop;
  ProgressBar bar("  vision", "frames");
  nlohmann::json frames = nlohmann::json::array();
  std::string ended;
  for (int f = 0; f < r.frames && !stop.requested() && ended.empty(); ++f) {
    bar.update(f, r.frames);
    const std::optional<FrameSetResult> set = next_frame_set(r, rig, f, ended);
    if (!set) {
      if (!o.json) std::cout << ended << ": no more frames after " << f << '\n';
    } else if (o.json) {
      frames.push_back(frame_set_json(*set));
    } else {
      print_frame_set(*set);
    }
  }
  if (ended.empty()) bar.update(r.frames, r.frames);
  bar.finish();
  if (o.json) {
    nlohmann::json j{{"frames", frames}, {"stopped", stop.requested()}};
    j["ended"] = ended.empty() ? nlohmann::json(nullptr) : nlohmann::json(ended);
    std::cout << j.dump(2) << '\n';
  } else if (stop.requested()) {
    std::cout << "stopped (Ctrl-C); cameras released\n";
  }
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

nlohmann::json vision_json(const VisionResult& v) {
  nlohmann::json images = nlohmann::json::array();
  for (const ImageResult& r : v.images) {
    images.push_back({{"image", r.input->path}, {"calibration", r.input->calibration_name}, {"panels", panels_json(r.found)},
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
int run_vision(const VisionOptions& opts) {
  const VisionRequest& o = opts.request;
  if (!o.cameras.empty()) return run_cameras(opts);
  if (o.images.empty()) throw VisionInputError("give at least one IMAGE or --camera SOURCE (or a subcommand: calibrate, cameras)");
  if (o.calibrations.size() > 1 && o.calibrations.size() != o.images.size()) {
    throw VisionInputError("--calibration: give one file for all images or one per image (" + std::to_string(o.images.size()) + ")");
  }
  const vision::VisionConfig config = vision_config_for(o.config, "lab", "--config");
  const nlohmann::json truth = read_truth(o.truth);
  const std::vector<ImageInput> inputs = read_inputs(o);  // bad input stops the run before any output is written
  const VisionResult result = analyse(o, config, inputs, truth);
  if (opts.json) {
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
  cmd->add_option("images", o->request.images,
                  "Images (PNG, JPEG...), 1 x 2 to 8192 x 8192 px (PNG and JPEG sizes are checked before decoding); with "
                  "several, the perceptual vector concatenates them in this order");
  cmd->add_option("--calibration", o->request.calibrations,
                  "Calibration file(s) (OpenCV YAML/JSON): one for all images or one per image; default IMAGE.yml beside each image");
  cmd->add_option("--fov", o->request.fov_deg, "Without a calibration: an ideal pinhole with this horizontal field of view (degrees)")
      ->check(cli::range({0.0, 180.0, true, true}));
  cmd->add_option("--config", o->request.config,
                  "Vision config (TOML); default scenarios/vision/lab.toml (with --camera sim:..., the rendered scenario's "
                  "scenarios/vision/NAME.toml when there is one)");
  cmd->add_option("--truth", o->request.truth, "Ground truth from `wmaze render` (truth.json): print and draw it beside the panels found");
  cmd->add_option("--overlay-dir", o->request.overlay_dir, "Where the IMAGE_overlay.png files go (default: beside each image)");
  cmd->add_flag("--no-overlay", o->request.no_overlay, "Write no overlay images");
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->add_option("--camera", o->request.cameras,
                  "Camera source instead of IMAGEs (repeat for a pair): dc1394[:GUID|:INDEX], files:DIR, files:VIDEO, sim:local "
                  "(rendered in-process) or sim:PATH (wmaze-sim's camera socket; each repeat takes its next camera)");
  cmd->add_option("--frames", o->request.frames, "With --camera: frames to process (Ctrl-C stops early)")
      ->check(cli::range(1, 100000000))
      ->capture_default_str();
  cmd->add_option("--scenario", o->request.scenario, "With --camera sim:local: the scenario rendered")->capture_default_str();
  cmd->add_option("--pose", o->request.pose, "With --camera sim:local: pose X,Y,THETA (m, m, deg)")->capture_default_str();
  cmd->add_option("--seed", o->request.seed, "With --camera sim:local: lighting and noise seed")->capture_default_str();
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
