// Reading a run folder into the page's hello.
#include "replay.hpp"

#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli/numbers.hpp"
#include "files/csv.hpp"
#include "learn/som.hpp"
#include "node_map.hpp"
#include "view/scene.hpp"
#include "sim/world/scenario.hpp"

namespace wmaze::view {

namespace {

using nlohmann::json;

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw ReplayError(p.string() + ": cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A CSV file as rows of named fields (the project's one reader), its errors as ReplayError; numbers are checked as
// the command line's are, and "nan" is a real number here (a run writes it for an unmeasured value).
class Csv {
 public:
  Csv(const std::filesystem::path& path, std::initializer_list<std::string_view> required) {
    try {
      table_ = files::read_csv(path, required);
    } catch (const files::CsvError& e) {
      throw ReplayError(e.what());
    }
  }
  [[nodiscard]] std::size_t size() const { return table_.rows.size(); }
  [[nodiscard]] const std::string& text(std::size_t row, std::string_view name) const { return table_.at(row, name); }
  [[nodiscard]] long long whole(std::size_t row, const std::string& name) const {
    try {
      return cli::whole_in(name, text(row, name), {-1e12, 1e12});
    } catch (const std::exception& e) {
      throw ReplayError(where(row) + e.what());
    }
  }
  [[nodiscard]] double real(std::size_t row, const std::string& name) const {
    const std::string& t = text(row, name);
    if (t == "nan" || t == "-nan") return std::numeric_limits<double>::quiet_NaN();
    try {
      return cli::real_in(name, t, {-1e12, 1e12});
    } catch (const std::exception& e) {
      throw ReplayError(where(row) + e.what());
    }
  }
  [[nodiscard]] bool has(std::string_view name) const { return table_.has_column(name); }

 private:
  [[nodiscard]] std::string where(std::size_t row) const {
    return table_.source + ": line " + std::to_string(table_.lines.at(row)) + ": ";
  }
  files::CsvTable table_;
};

int phase_number(const std::string& name, const std::string& where) {
  if (name == "untrained") return 0;
  if (name == "training") return 1;
  if (name == "evaluation") return 2;
  throw ReplayError(where + ": phase \"" + name + "\" is none of untrained, training, evaluation");
}

bool truth(const std::string& t) { return t == "1" || t == "true"; }

}  // namespace

json replay_hello(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) throw ReplayError(folder.string() + ": not a run folder (no such directory)");
  const auto params_path = folder / "parameters.json";
  const json params = json::parse(read_file(params_path), nullptr, false);
  if (params.is_discarded() || !params.is_object()) throw ReplayError(params_path.string() + ": not valid JSON");
  if (!params.contains("scenario") || !params["scenario"].contains("text") || !params["scenario"]["text"].is_string()) {
    throw ReplayError(params_path.string() + ": no scenario.text (the scenario the run used)");
  }
  world::Scenario scenario;
  try {
    scenario = world::parse_scenario(params["scenario"]["text"].get<std::string>(), params_path.string() + " scenario.text");
  } catch (const world::ScenarioError& e) {
    throw ReplayError(e.what());
  }
  json hello = {{"mode", "replay"}, {"folder", folder.string()}, {"scene", scene_json(scenario)}};
  json run = {{"seed", params.value("seed", json())}, {"trials", params.value("trials", json())}};
  hello["run"] = run;
  // The SOM, when its cache file is still there: the map of winning nodes.
  if (params.contains("som") && params["som"].contains("file") && params["som"]["file"].is_string()) {
    const std::filesystem::path som_file = params["som"]["file"].get<std::string>();
    hello["som"] = {{"width", params["som"].value("width", 0)}, {"height", params["som"].value("height", 0)}};
    hello["som"]["nodes"] = hello["som"]["width"].get<int>() * hello["som"]["height"].get<int>();
    if (!som_file.empty() && std::filesystem::is_regular_file(som_file, ec)) {
      try {
        const learn::Som som = learn::Som::load(som_file);
        hello["map"] = to_json(node_map(scenario, som));
      } catch (const std::exception&) {
        hello["som_note"] = som_file.string() + " could not be read: no node map";
      }
    } else {
      hello["som_note"] = "the SOM file " + som_file.string() + " is gone: no node map";
    }
  }
  const Csv episodes(folder / "episodes.csv", {"trial", "phase", "episode", "start_index", "moves", "found"});
  json rows = json::array();
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    rows.push_back({episodes.whole(i, "trial"),
                    phase_number(episodes.text(i, "phase"), (folder / "episodes.csv").string() + ": line " + std::to_string(i + 2)),
                    episodes.whole(i, "episode"), episodes.whole(i, "start_index"), episodes.whole(i, "moves"),
                    truth(episodes.text(i, "found")) ? 1 : 0,
                    episodes.has("goal_segment") ? episodes.whole(i, "goal_segment") : 0});
  }
  hello["episodes"] = rows;
  json paths = json::array();
  if (std::filesystem::is_regular_file(folder / "paths.csv", ec)) {
    const Csv p(folder / "paths.csv", {"trial", "phase", "episode", "goal_x_m", "goal_y_m", "x_m", "y_m", "heading_rad"});
    std::map<std::tuple<long long, int, long long>, std::size_t> index;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto key = std::make_tuple(p.whole(i, "trial"), phase_number(p.text(i, "phase"), "paths.csv"),
                                       p.whole(i, "episode"));
      auto it = index.find(key);
      if (it == index.end()) {
        it = index.emplace(key, paths.size()).first;
        const double gx = p.real(i, "goal_x_m");
        const double gy = p.real(i, "goal_y_m");
        json goal = std::isnan(gx) || std::isnan(gy) ? json() : json{gx, gy};
        paths.push_back({{"trial", std::get<0>(key)}, {"phase", std::get<1>(key)}, {"episode", std::get<2>(key)},
                         {"goal", goal}, {"points", json::array()}});
      }
      paths[it->second]["points"].push_back({p.real(i, "x_m"), p.real(i, "y_m"), p.real(i, "heading_rad")});
    }
  }
  hello["paths"] = paths;
  return hello;
}

}  // namespace wmaze::view
