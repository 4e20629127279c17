// The wmaze program as a user meets it: bad input exits 2 with file/line/key, nothing is overwritten.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reproduce/catalogue.hpp"
#include "reproduce/moving_platform.hpp"
#include "run_command.hpp"
#include "run/run_options.hpp"

namespace {

namespace fs = std::filesystem;

using wmaze::test::Ran;

Ran run(const std::string& args) { return wmaze::test::run_command(std::string(WMAZE_PROGRAM) + " " + args + " 2>&1"); }

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wmaze-app-test-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Program, a_panel_off_its_wall_exits_2_naming_file_line_and_key) {
  const fs::path dir = scratch("bad-scenario");
  std::ifstream in(std::string(WMAZE_SOURCE_DIR) + "/scenarios/sim.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string from = "centre = [4.0, -2.3]";
  const auto at = s.find(from);
  ASSERT_NE(at, std::string::npos);
  s.replace(at, from.size(), "centre = [3.0, -2.3]");
  const int line = 1 + static_cast<int>(std::count(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  const fs::path bad = dir / "bad.toml";
  std::ofstream(bad) << s;
  const Ran r = run("train --no-cache --scenario " + bad.string() + " --out " + (dir / "run").string());
  EXPECT_EQ(r.code, 2) << r.output;
  std::ostringstream where;
  where << bad.string() << ':' << line << ": panels[1].centre";
  EXPECT_NE(r.output.find(where.str()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "run"));
  fs::remove_all(dir);
}

TEST(Program, an_output_folder_with_results_is_not_overwritten) {
  const fs::path dir = scratch("existing-out");
  std::ofstream(dir / "summary.json") << "{\"mine\": true}\n";
  const Ran r = run("train --no-cache --trials 1 --training 1 --evaluation 1 --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("nothing was overwritten"), std::string::npos) << r.output;
  std::ifstream kept(dir / "summary.json");
  std::string content((std::istreambuf_iterator<char>(kept)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, "{\"mine\": true}\n");
  fs::remove_all(dir);
}

TEST(Program, an_unknown_option_or_value_exits_2) {
  EXPECT_EQ(run("train --no-such-option").code, 2);
  EXPECT_EQ(run("train --epsilon 1.5").code, 2);
  EXPECT_EQ(run("reproduce no-such-experiment").code, 2);
  EXPECT_EQ(run("sweep --grid bogus=1,2 --no-cache").code, 2);
}

// The catalogue is the one list of experiments: --list prints it, `all` and the groups expand from it, and the
// dispatch runs each id through the function its entry names.
TEST(Catalogue, list_json_names_every_id_and_the_groups_expand_as_before) {
  const Ran r = wmaze::test::run_command(std::string(WMAZE_PROGRAM) + " reproduce --list --json 2>/dev/null");
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json list = nlohmann::json::parse(r.output);
  std::vector<std::string> ids, nonstationary;
  nlohmann::json all;
  for (const auto& e : list) {
    ids.push_back(e.at("id").get<std::string>());
    EXPECT_FALSE(e.at("title").get<std::string>().empty()) << e.dump();
    if (e.at("group") == "nonstationary") nonstationary.push_back(ids.back());
    if (e.at("id") == "all") all = e.at("runs");
  }
  EXPECT_EQ(nonstationary, wmaze::app::ids_in_group("nonstationary"));
  ASSERT_TRUE(all.is_array());
  EXPECT_EQ(all.size(), 5u + nonstationary.size());  // the stationary five, then the rest
  EXPECT_EQ(all[0], "sweep-som8");
  EXPECT_EQ(ids, wmaze::app::catalogue_names());
  // The catalogue is also the dispatch: every experiment has the function that runs it, a group has none.
  for (const wmaze::app::CatalogueEntry& e : wmaze::app::catalogue()) {
    EXPECT_EQ(e.run == nullptr, e.group == "group") << e.id;
  }
  EXPECT_EQ(run("reproduce lab-nowhere").code, 2);
}

// One declaration per parameter: every name `sweep --grid` takes is an option of `wmaze train`, and parameters.json
// records each parameter that can change the results.
TEST(Parameters, the_grid_names_are_the_options_and_parameters_json_records_them) {
  const Ran help = run("train --help");
  ASSERT_EQ(help.code, 0);
  for (const std::string& name : wmaze::app::parameter_names()) {
    EXPECT_NE(help.output.find("--" + name + " "), std::string::npos) << name;
  }
  wmaze::app::RunOptions o;
  wmaze::app::set_parameter(o, "alpha", "0.5");
  wmaze::app::set_parameter(o, "place-cells", "on");
  const nlohmann::json j = wmaze::app::run_options_json(o);
  EXPECT_EQ(j.at("alpha"), 0.5);
  EXPECT_EQ(j.at("place-cells"), true);
  EXPECT_EQ(j.at("seed"), 2008);
  EXPECT_FALSE(j.contains("threads"));  // results do not depend on it
  EXPECT_THROW(wmaze::app::set_parameter(o, "threads", "2"), std::invalid_argument);
  EXPECT_THROW(wmaze::app::set_parameter(o, "alpha", "11"), std::invalid_argument);
}

// --version names the build: the project version and the git describe of the tree it was built from.
TEST(Program, version_names_the_project_version_and_the_git_describe) {
  const Ran r = run("--version");
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(r.output.rfind("wmaze 0.", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("(git "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("unknown"), std::string::npos) << r.output;  // the tests run in a checkout
  const Ran sim = wmaze::test::run_command(std::string(WMAZE_SIM_PROGRAM) + " --version");
  ASSERT_EQ(sim.code, 0);
  EXPECT_EQ(sim.output.substr(0, sim.output.find('(')), "wmaze-sim " + r.output.substr(6, r.output.find('(') - 6));
}

// --json on the commands that print results: stdout is one JSON document of a documented shape.
TEST(Program, reproduce_and_render_print_their_results_as_json) {
  const fs::path dir = scratch("json");
  const Ran rep = wmaze::test::run_command(std::string(WMAZE_PROGRAM) + " reproduce constant-reward --trials 1 --no-cache --json --out " +
                                           (dir / "rep").string() + " 2>/dev/null");
  ASSERT_EQ(rep.code, 0) << rep.output;
  const nlohmann::json r = nlohmann::json::parse(rep.output);
  EXPECT_EQ(r.at("folder"), (dir / "rep").string());
  ASSERT_EQ(r.at("tables").size(), 1u);
  const nlohmann::json& t = r.at("tables")[0];
  EXPECT_EQ(t.at("experiment"), "constant-reward");
  ASSERT_EQ(t.at("cells").size(), 2u);
  for (const auto& c : t.at("cells")) {
    EXPECT_GT(c.at("evaluation").at("mean_moves").get<double>(), 0.0);
    EXPECT_EQ(c.at("evaluation").at("ci95").size(), 2u);
  }
  const Ran ren = wmaze::test::run_command(std::string(WMAZE_PROGRAM) + " render --pose 2,2,0 --json --out " +
                                           (dir / "ren").string() + " 2>/dev/null");
  ASSERT_EQ(ren.code, 0) << ren.output;
  const nlohmann::json g = nlohmann::json::parse(ren.output);
  EXPECT_EQ(g.at("folder"), (dir / "ren").string());
  ASSERT_GE(g.at("cameras").size(), 1u);
  for (const auto& c : g.at("cameras")) {
    EXPECT_TRUE(fs::exists(dir / "ren" / c.at("image").get<std::string>()));
    EXPECT_EQ(c.at("size").size(), 2u);
    EXPECT_TRUE(c.at("panels").is_array());
  }
  EXPECT_FALSE(g.at("perceptual_vector").empty());
  fs::remove_all(dir);
}

// vision --camera: one result per frame set, printed as a line or gathered into one JSON document; the same seed
// gives the same vectors in both.
TEST(Program, vision_from_cameras_prints_the_same_frames_as_text_and_as_json) {
  const std::string args = "vision --camera sim:local --camera sim:local --frames 3 --seed 7 --no-overlay --quiet";
  const Ran j = wmaze::test::run_command(std::string(WMAZE_PROGRAM) + " " + args + " --json 2>/dev/null");
  ASSERT_EQ(j.code, 0) << j.output;
  const nlohmann::json doc = nlohmann::json::parse(j.output);
  ASSERT_EQ(doc.at("frames").size(), 3u);
  EXPECT_TRUE(doc.at("ended").is_null());
  EXPECT_FALSE(doc.at("stopped").get<bool>());
  const Ran t = wmaze::test::run_command(std::string(WMAZE_PROGRAM) + " " + args + " 2>/dev/null");
  ASSERT_EQ(t.code, 0) << t.output;
  std::istringstream lines(t.output);
  std::string line;
  std::size_t f = 0;
  while (std::getline(lines, line)) {
    const auto at = line.find("vector: ");
    if (at == std::string::npos) continue;
    ASSERT_LT(f, doc.at("frames").size()) << t.output;
    const nlohmann::json& frame = doc.at("frames")[f];
    EXPECT_EQ(frame.at("frame").get<std::size_t>(), f);
    ASSERT_EQ(frame.at("cameras").size(), 2u);
    for (const auto& cam : frame.at("cameras")) EXPECT_FALSE(cam.at("panels").empty());
    std::istringstream numbers(line.substr(at + 8));
    std::vector<float> printed;
    for (float x; numbers >> x;) printed.push_back(x);
    EXPECT_EQ(printed, frame.at("perceptual_vector").get<std::vector<float>>()) << line;
    ++f;
  }
  EXPECT_EQ(f, 3u) << t.output;
}

// The programs start without OpenCV's image and video codecs (and the ~230 libraries they bring); the first
// image read or written opens the plugin beside bin/, and a program copied without it says which file is missing.
TEST(Program, starts_without_the_image_codecs_and_opens_their_plugin_for_an_image) {
  for (const std::string program : {WMAZE_PROGRAM, WMAZE_SIM_PROGRAM}) {
    const Ran ldd = wmaze::test::run_command("ldd " + program + " 2>&1");
    ASSERT_EQ(ldd.code, 0) << ldd.output;
    for (const char* lib : {"libopencv_imgcodecs", "libopencv_videoio", "libgdal", "libavcodec", "libgstreamer"}) {
      EXPECT_EQ(ldd.output.find(lib), std::string::npos) << program << " links " << lib;
    }
  }
  const fs::path dir = scratch("codecs");
  ASSERT_EQ(run("render --pose 2,2,0 --quiet --out " + (dir / "ren").string()).code, 0);
  const Ran found = run("vision --no-overlay " + (dir / "ren" / "cam0.png").string());
  ASSERT_EQ(found.code, 0) << found.output;
  EXPECT_NE(found.output.find("panel(s)"), std::string::npos) << found.output;
  // The same program without lib/wmaze/ beside its bin/.
  fs::create_directories(dir / "alone" / "bin");
  fs::copy_file(WMAZE_PROGRAM, dir / "alone" / "bin" / "wmaze");
  const std::string alone = (dir / "alone" / "bin" / "wmaze").string();
  EXPECT_EQ(wmaze::test::run_command(alone + " --version").code, 0);
  const Ran missing = wmaze::test::run_command(alone + " vision --no-overlay " + (dir / "ren" / "cam0.png").string() + " 2>&1");
  EXPECT_EQ(missing.code, 1) << missing.output;
  EXPECT_NE(missing.output.find((dir / "alone" / "lib" / "wmaze" / "libwmaze_codecs.so").string()), std::string::npos)
      << missing.output;
  fs::remove_all(dir);
}

TEST(Program, train_writes_a_run_folder_and_a_json_summary) {
  const fs::path dir = scratch("train-json");
  const Ran r = run("train --no-cache --trials 2 --training 10 --evaluation 8 --json --out " + (dir / "run").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"evaluation\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"geometric_floor\""), std::string::npos) << r.output;
  for (const char* f : {"parameters.json", "episodes.csv", "summary.json"}) EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
  fs::remove_all(dir);
}

// wmaze run with cameras of its own (FireWire, replayed files): the camera set is checked before any device is
// opened, and a bad one exits 2 without a run folder.
TEST(Program, run_with_files_cameras_wants_a_calibration_per_camera_and_the_scenarios_vector_size) {
  const fs::path dir = scratch("run-cameras");
  fs::create_directories(dir / "frames");
  const std::string devices = "run --pioneer /dev/null --ir /dev/null --out " + (dir / "run").string();
  const std::string cam = " --camera files:" + (dir / "frames").string();

  Ran r = run(devices + cam);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("give --calibration FILE"), std::string::npos) << r.output;

  r = run(devices + cam + cam + cam + " --calibration a.yml --calibration b.yml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("one per --camera (3), not 2"), std::string::npos) << r.output;

  r = run(devices + cam + " --calibration " + (dir / "missing.yml").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("missing.yml"), std::string::npos) << r.output;

  // One camera with a valid calibration (the renderer's) is a third of the sim scenario's vector.
  ASSERT_EQ(run("render --scenario sim --pose 1,-1,0 --out " + (dir / "render").string()).code, 0);
  r = run(devices + cam + " --calibration " + (dir / "render" / "cam0.yml").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("values, but scenario sim's perceptual vector has 54"), std::string::npos) << r.output;

  r = run(devices + " --camera sim:" + (dir / "camera.sock").string() + cam);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("give it alone"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "run"));
  fs::remove_all(dir);
}

}  // namespace
