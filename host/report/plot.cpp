// Plots from run folders: the CSV stays the source of truth, the derived curves.csv and the gnuplot scripts are
// written beside it so every image can be redrawn or restyled by hand.
#include "report/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "experiment/results.hpp"
#include "files/csv.hpp"
#include "cli/usage_error.hpp"
#include "sim/world/scenario.hpp"

namespace wmaze::app {

using cli::UsageError;

namespace {

// The shared reader; its errors are bad input here (exit code 2).
files::CsvTable read_csv(const std::filesystem::path& file) {
  try {
    return files::read_csv(file);
  } catch (const files::CsvError& e) {
    throw UsageError(e.what());
  }
}

// A column's index, as the int the loops below use; a missing column is bad input.
int column(const files::CsvTable& csv, std::string_view name) {
  try {
    return static_cast<int>(csv.column(name));
  } catch (const files::CsvError& e) {
    throw UsageError(e.what());
  }
}

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return nlohmann::json::object();
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
}

// Per training episode over trials: the mean of each trial's four-episode moving average, and its 95% CI.
struct Curve {
  std::vector<double> mean, low, high;
};

Curve training_curve(const std::filesystem::path& episodes_csv) {
  const files::CsvTable csv = read_csv(episodes_csv);
  const int c_trial = column(csv, "trial");
  const int c_phase = column(csv, "phase");
  const int c_episode = column(csv, "episode");
  const int c_moves = column(csv, "moves");
  std::map<int, std::vector<double>> by_trial;
  for (const auto& r : csv.rows) {
    if (r[static_cast<std::size_t>(c_phase)] != "training") continue;
    auto& v = by_trial[std::stoi(r[static_cast<std::size_t>(c_trial)])];
    const auto e = static_cast<std::size_t>(std::stoi(r[static_cast<std::size_t>(c_episode)]));
    if (v.size() <= e) v.resize(e + 1, 0.0);
    v[e] = std::stod(r[static_cast<std::size_t>(c_moves)]);
  }
  Curve c;
  if (by_trial.empty()) return c;
  std::size_t len = 0;
  for (auto& [t, v] : by_trial) {
    std::vector<double> ma(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::size_t from = i >= 3 ? i - 3 : 0;
      double s = 0.0;
      for (std::size_t k = from; k <= i; ++k) s += v[k];
      ma[i] = s / static_cast<double>(i - from + 1);
    }
    v = ma;
    len = std::max(len, v.size());
  }
  std::vector<double> at;  // the trials' values at episode i
  for (std::size_t i = 0; i < len; ++i) {
    at.clear();
    for (const auto& [k, v] : by_trial) {
      if (i < v.size()) at.push_back(v[i]);
    }
    const experiment::MeanCi m = experiment::mean_ci(at);
    c.mean.push_back(m.mean);
    c.low.push_back(m.low);
    c.high.push_back(m.high);
  }
  return c;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    if (ch == '\n') {
      out += "\\n";
      continue;
    }
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

}  // namespace

void run_gnuplot(const std::filesystem::path& folder, const std::string& script_name) {
  const std::string cmd = "cd " + quote(folder.string()) + " && gnuplot " + quote(script_name) + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("plot: cannot start gnuplot");
  std::string output;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) output += buf;
  const int rc = pclose(pipe);
  if (rc != 0) {
    throw std::runtime_error("plot: gnuplot failed on " + (folder / script_name).string() + " (is gnuplot-nox "
                             "installed?):\n" + output);
  }
}

namespace {

std::string title_of(const std::filesystem::path& folder, const nlohmann::json& params) {
  std::string name = folder.filename().string();
  if (params.contains("experiment") && params["experiment"].contains("label")) {
    name = params["experiment"]["label"].get<std::string>();
  }
  std::string detail;
  const auto& l = params.value("learner", nlohmann::json::object());
  if (l.contains("critic")) {
    const auto& c = l["critic"];
    detail = fmt::format("alpha {:g}, lambda {:g}, epsilon {:g}, mu {:g}", c.value("learning_rate", 0.0),
                         c.value("lambda", 0.0), c.value("exploration", 0.0), c.value("initial_mean", 0.0));
  } else if (l.contains("mlp")) {
    const auto& m = l["mlp"];
    detail = fmt::format("MLP {}, alpha {:g}, lambda {:g}, epsilon {:g}, input x{:g}, {} traces",
                         m.value("structure", ""), m.value("learning_rate", 0.0), m.value("lambda", 0.0),
                         m.value("exploration", 0.0), m.value("input_scale", 1.0), m.value("trace", ""));
  }
  if (l.contains("nonstationary")) detail += ", " + l["nonstationary"].value("method", "");
  if (l.contains("nonstationary") && l["nonstationary"].value("method", "") == "forgetting") {
    detail += " (" + l["nonstationary"]["forgetting"].value("when", "") + ")";
  }
  detail += fmt::format(", {} trials", params.value("trials", 0));
  std::replace(detail.begin(), detail.end(), '_', ' ');  // enhanced text would subscript after '_'
  return name + "\n{/*0.8 " + detail + "}";
}

std::filesystem::path learning_curve(const std::filesystem::path& folder, std::vector<std::filesystem::path>& out) {
  const nlohmann::json params = read_json(folder / "parameters.json");
  const Curve c = training_curve(folder / "episodes.csv");
  if (c.mean.empty()) return {};
  // Baselines: baseline-*/ run folders beside, each placed at the episodes where its goal started.
  std::vector<double> base(c.mean.size(), std::nan(""));
  bool any_base = false;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (!entry.is_directory() || !entry.path().filename().string().starts_with("baseline-")) continue;
    const nlohmann::json bp = read_json(entry.path() / "parameters.json");
    const Curve b = training_curve(entry.path() / "episodes.csv");
    for (const auto& off : bp["baseline"]["offsets"]) {
      const auto o = off.get<std::size_t>();
      for (std::size_t i = 0; i < b.mean.size() && o + i < base.size(); ++i) base[o + i] = b.mean[i];
      any_base = true;
    }
  }
  std::string csv = "episode,mean_ma4,ci95_low,ci95_high,baseline_ma4\n";
  for (std::size_t i = 0; i < c.mean.size(); ++i) {
    csv += fmt::format("{},{:.4f},{:.4f},{:.4f},{}\n", i + 1, c.mean[i], c.low[i], c.high[i],
                       std::isnan(base[i]) ? std::string("NaN") : fmt::format("{:.4f}", base[i]));
  }
  std::ofstream(folder / "curves.csv") << csv;

  std::string gp;
  gp += "# Learning curve: the four-episode moving average of moves per episode, averaged over trials (from curves.csv).\n";
  gp += "set datafile separator ','\nset datafile missing 'NaN'\n";
  gp += "set title " + quote(title_of(folder, params)) + " enhanced\n";
  gp += "set xlabel 'training episode'\nset ylabel 'moves per episode (4-episode moving average)'\n";
  gp += fmt::format("set xrange [1:{}]\nset yrange [0:{}]\n", c.mean.size(), params.value("max_moves", 50) + 2);
  gp += "set key at graph 0.99,graph 0.03 bottom right opaque box font ',9'\nset grid ytics lc rgb '#dddddd'\n";
  int k = 0;
  for (const auto& m : params.value("goal_schedule", nlohmann::json::array())) {
    const int e = m.value("episode", 0);
    if (e <= 0) continue;
    gp += fmt::format("set arrow {} from {},graph 0 to {},graph 1 nohead dt 2 lw 1.5 lc rgb '#555555'\n", ++k, e + 0.5,
                      e + 0.5);
    gp += fmt::format("set label {} 'goal -> ({:g}, {:g})' at {},graph 0.97 left offset 0.5,0 font ',9'\n", k,
                      m.value("x_m", 0.0), m.value("y_m", 0.0), e + 0.5);
  }
  std::string plot = "plot 'curves.csv' every ::1 using 1:3:4 with filledcurves lc rgb '#a6c8ff' fs transparent "
                     "solid 0.5 title '95% CI over trials'";
  if (any_base) {
    plot += ", \\\n     '' every ::1 using 1:5 with lines lw 1.5 lc rgb '#d62728' title 'baseline (no prior "
            "learning, same goal and seeds)'";
  }
  plot += ", \\\n     '' every ::1 using 1:2 with lines lw 1.5 lc rgb '#1f4e9c' title 'this learner'";
  gp += "set terminal pngcairo size 1100,600 enhanced font 'Sans,10'\nset output 'learning_curve.png'\n" + plot + "\n";
  gp += "set terminal svg size 1100,600 enhanced font 'Sans,10'\nset output 'learning_curve.svg'\nreplot\nunset output\n";
  std::ofstream(folder / "learning_curve.gp") << gp;
  run_gnuplot(folder, "learning_curve.gp");
  out.push_back(folder / "learning_curve.png");
  out.push_back(folder / "learning_curve.svg");
  return folder / "learning_curve.png";
}

const char* colour_rgb(world::Colour c) {
  switch (c) {
    case world::Colour::kBlue:
      return "#1f5fd6";
    case world::Colour::kGreen:
      return "#2ca02c";
    case world::Colour::kYellow:
      return "#e6c200";
    case world::Colour::kRed:
      return "#d62728";
  }
  return "#000000";
}

// The first step of a recorded episode in paths.csv: where it started and how it ended.
struct PathEpisode {
  int episode;
  double gx, gy;
  int moves;
  bool found;
  double x0, y0, h0;
};

std::vector<PathEpisode> path_episodes(const files::CsvTable& csv) {
  const int c_ep = column(csv, "episode");
  const int c_gx = column(csv, "goal_x_m");
  const int c_gy = column(csv, "goal_y_m");
  const int c_moves = column(csv, "moves");
  const int c_found = column(csv, "found");
  const int c_step = column(csv, "step");
  const int c_x = column(csv, "x_m");
  const int c_y = column(csv, "y_m");
  const int c_h = column(csv, "heading_rad");
  std::vector<PathEpisode> eps;
  for (const auto& r : csv.rows) {
    if (std::stoi(r[static_cast<std::size_t>(c_step)]) != 0) continue;
    const auto at = [&](int c) { return r[static_cast<std::size_t>(c)]; };
    eps.push_back({std::stoi(at(c_ep)), std::stod(at(c_gx)), std::stod(at(c_gy)), std::stoi(at(c_moves)),
                   at(c_found) == "1", std::stod(at(c_x)), std::stod(at(c_y)), std::stod(at(c_h))});
  }
  return eps;
}

// Panels: consecutive recorded episodes in groups of up to four (one per start), as recorded: the first four after
// each goal move and the last four before the next.
std::vector<std::vector<PathEpisode>> path_panels(const std::vector<PathEpisode>& eps) {
  std::vector<std::vector<PathEpisode>> panels;
  for (const PathEpisode& e : eps) {
    if (panels.empty() || panels.back().size() == 4 || e.episode != panels.back().back().episode + 1 ||
        e.gx != panels.back().back().gx || e.gy != panels.back().back().gy) {
      panels.emplace_back();
    }
    panels.back().push_back(e);
  }
  return panels;
}

// The gnuplot commands of one panel: the arena (walls, panels, avoidance margin, platform), each episode's start
// arrow and its path.
std::string path_panel(const world::Scenario& s, const std::vector<PathEpisode>& pan) {
  const world::Vec2 lo = s.min_corner();
  const world::Vec2 hi = s.max_corner();
  const double margin = s.avoidance.rule == world::AvoidanceRule::kSimWalls ? s.avoidance.trigger_m : 0.8;
  const char* kPathColours[4] = {"#1f4e9c", "#ff7f0e", "#7b3294", "#008080"};
  std::string obj;
  int n = 0;
  obj += "unset arrow\nunset object\nunset label\n";
  for (const world::Wall& w : s.walls) {
    obj += fmt::format("set arrow {} from {},{} to {},{} nohead lw 2 lc rgb 'black' back\n", ++n, w.from.x, w.from.y,
                       w.to.x, w.to.y);
  }
  for (const world::Panel& pl : s.panels) {
    obj += fmt::format("set arrow {} from {},{} to {},{} nohead lw 6 lc rgb '{}' back\n", ++n, pl.end_a.x,
                       pl.end_a.y, pl.end_b.x, pl.end_b.y, colour_rgb(pl.colour));
  }
  obj += fmt::format(
      "set object 1 rect from {},{} to {},{} fs empty border lc rgb '#888888' dt 2 lw 1 back\n", lo.x + margin,
      lo.y + margin, hi.x - margin, hi.y - margin);
  obj += fmt::format("set object 2 circle at {},{} size {} fc rgb '#9fd3ff' fs transparent solid 0.5 border lc "
                     "rgb '#3a8fd6' back\n",
                     pan.front().gx, pan.front().gy, s.platform.radius_m);
  std::string plot = "plot ";
  std::string title = fmt::format("episodes {}-{}:", pan.front().episode + 1, pan.back().episode + 1);
  for (std::size_t k = 0; k < pan.size(); ++k) {
    const PathEpisode& e = pan[k];
    obj += fmt::format("set arrow {} from {},{} to {},{} head filled size 0.25,20 lw 2 lc rgb '{}' front\n", ++n,
                       e.x0, e.y0, e.x0 + 0.6 * std::cos(e.h0), e.y0 + 0.6 * std::sin(e.h0), kPathColours[k]);
    title += fmt::format(" {}{}", e.moves, e.found ? "" : "x");
    if (k > 0) plot += ", ";
    plot += fmt::format("'paths.csv' every ::1 using ($3=={} ? $9 : NaN):10 with linespoints lw 1.5 pt 7 ps 0.3 "
                        "lc rgb '{}'",
                        e.episode, kPathColours[k]);
  }
  return obj + "set title " + quote(title + " moves (x: not found)") + " font ',8'\n" + plot + "\n";
}

void paths_plot(const std::filesystem::path& folder, std::vector<std::filesystem::path>& out) {
  const auto file = folder / "paths.csv";
  if (!std::filesystem::exists(file)) return;
  const nlohmann::json params = read_json(folder / "parameters.json");
  if (!params.contains("scenario") || !params["scenario"].contains("text")) return;
  const world::Scenario s = world::parse_scenario(params["scenario"]["text"].get<std::string>(), "parameters.json");
  const std::vector<PathEpisode> eps = path_episodes(read_csv(file));
  if (eps.empty()) return;
  const std::vector<std::vector<PathEpisode>> panels = path_panels(eps);
  const world::Vec2 lo = s.min_corner();
  const world::Vec2 hi = s.max_corner();
  const int cols = std::min<int>(4, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  const double aspect = (hi.y - lo.y) / (hi.x - lo.x);
  const int pw = 360;
  const int ph = static_cast<int>(pw * aspect) + 40;
  std::string gp = "# Robot paths of recorded episodes (from paths.csv), as the thesis' Figs 4.2 and 4.4.\n";
  gp += "set datafile separator ','\nset size ratio -1\nunset key\nset tics font ',7'\n";
  gp += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", lo.x - 0.3, hi.x + 0.3, lo.y - 0.3, hi.y + 0.3);
  std::string body;
  for (const auto& pan : panels) body += path_panel(s, pan);
  const std::string heading =
      "set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols) + " title " +
      quote(folder.filename().string() +
            ": trial 0, platform (blue disc), avoidance margin (dashed), start pose (arrow)") +
      " font ',10'\n";
  const std::string size = fmt::format("size {},{}", pw * cols, ph * rows + 30);
  gp += "set terminal pngcairo " + size + " font 'Sans,9'\nset output 'paths.png'\n" + heading + body +
        "unset multiplot\n";
  gp += "set terminal svg " + size + " font 'Sans,9'\nset output 'paths.svg'\n" + heading + body +
        "unset multiplot\nunset output\n";
  std::ofstream(folder / "paths.gp") << gp;
  run_gnuplot(folder, "paths.gp");
  out.push_back(folder / "paths.png");
  out.push_back(folder / "paths.svg");
}

void collect(const std::filesystem::path& folder, std::vector<std::filesystem::path>& out, int depth) {
  if (std::filesystem::exists(folder / "episodes.csv") &&
      !folder.filename().string().starts_with("baseline-")) {
    const auto files = plot_run_folder(folder);
    out.insert(out.end(), files.begin(), files.end());
  }
  if (depth > 4) return;
  std::vector<std::filesystem::path> subs;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.is_directory()) subs.push_back(entry.path());
  }
  std::sort(subs.begin(), subs.end());
  for (const auto& sub : subs) collect(sub, out, depth + 1);
}

}  // namespace

std::vector<std::filesystem::path> plot_run_folder(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> out;
  learning_curve(folder, out);
  paths_plot(folder, out);
  return out;
}

std::vector<std::filesystem::path> plot_folder(const std::filesystem::path& folder) {
  if (!std::filesystem::is_directory(folder)) throw UsageError("plot: " + folder.string() + " is not a folder");
  std::vector<std::filesystem::path> out;
  collect(folder, out, 0);
  if (out.empty()) {
    throw UsageError("plot: no run folder (episodes.csv with training episodes) in or below " + folder.string());
  }
  return out;
}

}  // namespace wmaze::app
