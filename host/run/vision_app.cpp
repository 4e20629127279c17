// Shared helpers of the camera and vision subcommands.
#include "run/vision_app.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "files/lookup.hpp"
#include "cli/numbers.hpp"
#include "io/camera_source.hpp"
#include "io/image_file.hpp"
#include "vision/vision_config.hpp"

namespace wmaze::app {

namespace fs = std::filesystem;

fs::path shipped_file(const std::string& relative) { return files::find_shipped(relative).found; }

fs::path scenario_file(const std::string& name_or_path) {
  const files::Lookup l = files::find_scenario(name_or_path);
  if (l.found.empty()) throw VisionInputError("--scenario: no scenario \"" + name_or_path + "\"" + l.tried_text());
  return l.found;
}

world::Pose parse_pose(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    double x = 0.0;
    if (!cli::read_real(part, x).empty()) {
      throw VisionInputError("--pose: \"" + text + "\" is not X,Y,THETA (metres, metres, degrees)");
    }
    v.push_back(x);
  }
  if (v.size() != 3) throw VisionInputError("--pose: \"" + text + "\" is not X,Y,THETA (metres, metres, degrees)");
  return {v[0], v[1], v[2] * std::numbers::pi / 180.0};
}

vision::CameraCalibration calibration_of(const world::LensModel& lens) {
  vision::CameraCalibration c;
  c.image_size = lens.image_size();
  c.camera_matrix = lens.camera_matrix();
  c.distortion = lens.distortion();
  return c;
}

vision::PanelColour to_vision(world::Colour c) { return static_cast<vision::PanelColour>(static_cast<int>(c)); }

nlohmann::json truth_to_json(const std::vector<world::PanelTruth>& truth) {
  nlohmann::json panels = nlohmann::json::array();
  for (const world::PanelTruth& t : truth) {
    nlohmann::json p{{"panel", t.panel},
                     {"colour", std::string(world::colour_name(t.colour))},
                     {"distorted", {{"left_px", t.left_px}, {"right_px", t.right_px}, {"top_px", t.top_px}, {"bottom_px", t.bottom_px}}},
                     {"fully_visible", t.fully_visible}};
    if (t.in_pinhole) {
      p["undistorted"] = {{"left_px", t.pinhole.left_px}, {"right_px", t.pinhole.right_px}, {"top_px", t.pinhole.top_px},
                          {"bottom_px", t.pinhole.bottom_px}, {"height_px", t.pinhole.height_px()}};
    } else {
      p["undistorted"] = nullptr;
    }
    panels.push_back(p);
  }
  return panels;
}

std::vector<vision::ReferencePanel> reference_from_json(const nlohmann::json& panels) {
  std::vector<vision::ReferencePanel> out;
  for (const auto& p : panels) {
    if (!p.contains("undistorted") || p["undistorted"].is_null()) continue;
    vision::ReferencePanel r;
    if (!vision::parse_colour(p.at("colour").get<std::string>(), r.colour)) throw VisionInputError("truth: unknown colour");
    const auto& u = p["undistorted"];
    r.left_px = u.at("left_px").get<double>();
    r.right_px = u.at("right_px").get<double>();
    r.top_px = u.at("top_px").get<double>();
    r.bottom_px = u.at("bottom_px").get<double>();
    out.push_back(r);
  }
  return out;
}

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const VisionInputError& e) {
    std::fprintf(stderr, "wmaze: %s\n", e.what());
  } catch (const world::ScenarioError& e) {
    std::fprintf(stderr, "wmaze: %s\n", e.what());
  } catch (const vision::CalibrationError& e) {
    std::fprintf(stderr, "wmaze: %s\n", e.what());
  } catch (const vision::VisionConfigError& e) {
    std::fprintf(stderr, "wmaze: %s\n", e.what());
  } catch (const nlohmann::json::exception& e) {
    std::fprintf(stderr, "wmaze: malformed truth file: %s\n", e.what());
  } catch (const io::ImageError& e) {
    std::fprintf(stderr, "wmaze: %s\n", e.what());
  } catch (const io::CameraError& e) {
    std::fprintf(stderr, "wmaze: %s\n", e.what());
    return 1;  // the device, not the command line
  } catch (const cv::Exception& e) {
    // OpenCV's own text names its source files; the function is the most a user can act on.
    std::fprintf(stderr, "wmaze: OpenCV could not process the input (in %s)\n", e.func.c_str());
    return 1;
  }
  return 2;
}

}  // namespace wmaze::app
