// wmaze render: the scenario's cameras as rendered images from one pose, with their ground truth and lens files.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "codecs/codecs.hpp"
#include "sim/world/blob_finder.hpp"
#include "sim/world/render.hpp"
#include "run/vision_app.hpp"
#include "vision_commands.hpp"

namespace wmaze::app {

namespace {
struct RenderOptions {
  std::string scenario = "lab";
  std::string pose;
  std::string out;
  std::uint64_t seed = 1;
  bool ideal = false;
  bool force = false;
  bool json = false;
};

int run_render(const RenderOptions& o) {
  namespace fs = std::filesystem;
  world::Scenario scenario = world::load_scenario(scenario_file(o.scenario));
  const world::Pose pose = parse_pose(o.pose);
  if (scenario.clearance_m({pose.x_m, pose.y_m}) <= 0.0) {
    throw VisionInputError("--pose: (" + std::to_string(pose.x_m) + ", " + std::to_string(pose.y_m) + ") is outside the arena");
  }
  if (o.ideal) {  // the lens stays; the light is even and the sensor perfect
    world::RenderParams& p = scenario.render;
    p.exposure_min = p.exposure_max = 1.0;
    p.colour_temperature_min_k = p.colour_temperature_max_k = 6500.0;
    p.vignetting = p.noise_sigma = p.blur_sigma_px = 0.0;
  }
  world::Renderer renderer(scenario);
  const fs::path dir(o.out);
  const int n = renderer.camera_count();
  std::vector<fs::path> outputs{dir / "truth.json"};
  for (int c = 0; c < n; ++c) {
    outputs.push_back(dir / ("cam" + std::to_string(c) + ".png"));
    outputs.push_back(dir / ("cam" + std::to_string(c) + ".yml"));
  }
  if (!o.force) {
    for (const fs::path& p : outputs) {
      if (fs::exists(p)) throw VisionInputError("--out: " + p.string() + " exists (nothing written; --force overwrites)");
    }
  }
  fs::create_directories(dir);
  world::Rng rng(o.seed);
  const world::BlobFinder finder(scenario);
  std::vector<float> vector(static_cast<std::size_t>(finder.size()));
  finder.perceive(pose, vector.data());
  nlohmann::json truth{{"scenario", scenario.name},
                       {"source", scenario.source},
                       {"pose", {{"x_m", pose.x_m}, {"y_m", pose.y_m}, {"heading_rad", pose.heading_rad}}},
                       {"seed", o.seed},
                       {"perceptual_vector", vector},
                       {"cameras", nlohmann::json::array()}};
  cv::Mat image;
  for (int c = 0; c < n; ++c) {
    const world::Lighting light = world::draw_lighting(renderer.params(), rng);
    renderer.render(pose, c, light, rng, image);
    const std::string stem = "cam" + std::to_string(c);
    if (!codecs::imwrite((dir / (stem + ".png")).string(), image)) throw VisionInputError("cannot write " + (dir / (stem + ".png")).string());
    vision::save_calibration(dir / (stem + ".yml"), calibration_of(renderer.lens(c)));
    const auto panels = renderer.truth(pose, c);
    truth["cameras"].push_back({{"image", stem + ".png"},
                                {"calibration", stem + ".yml"},
                                {"lighting", {{"exposure", light.exposure}, {"colour_temperature_k", light.colour_temperature_k}}},
                                {"panels", truth_to_json(panels)}});
    truth["cameras"].back()["size"] = {image.cols, image.rows};
  }
  std::ofstream(dir / "truth.json") << truth.dump(2) << '\n';
  // The result computed; now the report: the same truth.json on stdout, or a line per file.
  if (o.json) {
    nlohmann::json out = truth;
    out["folder"] = dir.string();
    std::cout << out.dump(2) << '\n';
    return 0;
  }
  for (const nlohmann::json& c : truth["cameras"]) {
    std::cout << (dir / c["image"].get<std::string>()).string() << ": " << c["size"][0] << " x " << c["size"][1] << ", "
              << c["panels"].size() << " panels visible, exposure " << c["lighting"]["exposure"].get<double>() << ", "
              << c["lighting"]["colour_temperature_k"].get<double>() << " K\n";
  }
  std::cout << (dir / "truth.json").string() << ": ground truth (distorted and undistorted boxes, perceptual vector)\n";
  return 0;
}
}  // namespace

void add_render_command(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render the scenario's cameras from a pose: PNG images, lens files, ground truth JSON");
  cmd->add_option("--scenario", o->scenario, "Scenario name (scenarios/NAME.toml) or file")->capture_default_str();
  cmd->add_option("--pose", o->pose, "Robot pose X,Y,THETA (metres, metres, degrees counter-clockwise from +x)")->required();
  cmd->add_option("--out", o->out, "Output folder (camN.png, camN.yml, truth.json)")->required();
  cmd->add_option("--seed", o->seed, "Seed of the lighting and sensor-noise stream")->capture_default_str();
  cmd->add_flag("--ideal", o->ideal, "Even light and a perfect sensor (the lens stays)");
  cmd->add_flag("--force", o->force, "Overwrite existing output files");
  cmd->add_flag("--json", o->json, "Print the ground truth (truth.json, with the folder) as JSON instead of a line per file");
  cmd->callback([o, &run] { run = [o] { return guarded([o] { return run_render(*o); }); }; });
}

}  // namespace wmaze::app
