// Loads and checks a scenario file (toml++): every error names the file, the line and the key.
#include "scenario.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>
#include <toml++/toml.h>

#include "files/toml_reader.hpp"

namespace wmaze::world {

std::string_view colour_name(Colour c) {
  switch (c) {
    case Colour::kBlue: return "blue";
    case Colour::kGreen: return "green";
    case Colour::kYellow: return "yellow";
    case Colour::kRed: return "red";
  }
  return "?";
}

std::array<int, kColourCount> Scenario::bins_per_colour() const {
  std::array<int, kColourCount> bins{};
  for (const Panel& p : panels) ++bins[static_cast<std::size_t>(p.colour)];
  return bins;
}

int Scenario::bins_per_camera() const { return static_cast<int>(panels.size()); }

int Scenario::perception_size() const { return bins_per_camera() * static_cast<int>(cameras.size()); }

Vec2 Scenario::min_corner() const {
  Vec2 m{walls.front().from};
  for (const Wall& w : walls) m = {std::min(m.x, w.from.x), std::min(m.y, w.from.y)};
  return m;
}

Vec2 Scenario::max_corner() const {
  Vec2 m{walls.front().from};
  for (const Wall& w : walls) m = {std::max(m.x, w.from.x), std::max(m.y, w.from.y)};
  return m;
}

Vec2 Scenario::centre() const { return 0.5 * (min_corner() + max_corner()); }

double Scenario::clearance_m(Vec2 p) const {
  double c = std::numeric_limits<double>::infinity();
  for (const Wall& w : walls) c = std::min(c, dot(w.inward_normal, p) - w.offset_m);
  return c;
}

namespace {

constexpr double kOnWallTolerance_m = 1e-6;

using Reader = files::TomlReader<ScenarioError>;

Vec2 point(const Reader& r, const toml::node& n, std::string_view key) {
  const auto xy = r.pair(n, key, "a point [x, y] in metres");
  return {xy[0], xy[1]};
}
Vec2 point(const Reader& r, const toml::table& t, std::string_view path, std::string_view key) {
  return point(r, r.need(t, path, key), Reader::join(path, key));
}

Colour parse_colour(const Reader& r, const toml::table& t, std::string_view path) {
  const std::string s = r.string(t, path, "colour");
  if (s == "blue") return Colour::kBlue;
  if (s == "green") return Colour::kGreen;
  if (s == "yellow") return Colour::kYellow;
  if (s == "red") return Colour::kRed;
  r.fail(t.get("colour"), Reader::join(path, "colour"), "must be blue, green, yellow or red, got \"" + s + "\"");
}

void read_walls(const Reader& r, const toml::table& root, Scenario& s) {
  const toml::array& walls = r.array(root, "", "walls");
  if (walls.size() < 3) r.fail(&walls, "walls", "need at least 3 walls forming a closed polygon");
  if (walls.size() > 16) r.fail(&walls, "walls", "at most 16 walls");
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const std::string path = Reader::index("walls", i);
    const toml::table& t = r.element_table(walls, i, "walls");
    r.only_keys(t, path, {"name", "from", "to"});
    Wall w;
    w.name = r.string(t, path, "name");
    w.from = point(r, t, path, "from");
    w.to = point(r, t, path, "to");
    const Vec2 d = w.to - w.from;
    const double len = norm(d);
    if (!(len > 0.0)) r.fail(&t, path, "wall has zero length");
    w.inward_normal = {-d.y / len, d.x / len};  // left of the direction: inside for a counter-clockwise polygon
    w.offset_m = dot(w.inward_normal, w.from);
    for (const Wall& other : s.walls) {
      if (other.name == w.name) r.fail(t.get("name"), Reader::join(path, "name"), "duplicate wall name " + w.name);
    }
    s.walls.push_back(w);
  }
  for (std::size_t i = 0; i < s.walls.size(); ++i) {
    const Wall& a = s.walls[i];
    const Wall& b = s.walls[(i + 1) % s.walls.size()];
    const std::string path = Reader::index("walls", (i + 1) % s.walls.size());
    const toml::node* where = walls.get((i + 1) % s.walls.size());
    if (norm(a.to - b.from) > kOnWallTolerance_m) r.fail(where, path + ".from", "must equal the previous wall's `to` (closed polygon)");
    if (cross(a.to - a.from, b.to - b.from) <= 0.0) {
      r.fail(where, path, "the walls must form a convex polygon listed counter-clockwise");
    }
  }
}

void read_panels(const Reader& r, const toml::table& root, Scenario& s) {
  const toml::array& panels = r.array(root, "", "panels");
  if (panels.empty()) r.fail(&panels, "panels", "need at least one panel");
  if (panels.size() > 64) r.fail(&panels, "panels", "at most 64 panels");
  std::vector<double> along;  // position of each panel's centre along its wall
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const std::string path = Reader::index("panels", i);
    const toml::table& t = r.element_table(panels, i, "panels");
    r.only_keys(t, path, {"colour", "wall", "centre", "width_m", "bottom_m", "top_m"});
    Panel p;
    p.colour = parse_colour(r, t, path);
    const std::string wall_name = r.string(t, path, "wall");
    auto it = std::find_if(s.walls.begin(), s.walls.end(), [&](const Wall& w) { return w.name == wall_name; });
    if (it == s.walls.end()) r.fail(t.get("wall"), Reader::join(path, "wall"), "no wall named \"" + wall_name + "\"");
    p.wall = static_cast<int>(it - s.walls.begin());
    p.centre = point(r, t, path, "centre");
    p.width_m = r.positive(t, path, "width_m");
    p.bottom_m = r.non_negative(t, path, "bottom_m");
    p.top_m = r.number(t, path, "top_m");
    if (!(p.top_m > p.bottom_m)) r.fail(t.get("top_m"), Reader::join(path, "top_m"), "must be above bottom_m");
    const Wall& w = *it;
    const Vec2 d = w.to - w.from;
    const double len = norm(d);
    const Vec2 u = (1.0 / len) * d;
    const double off = dot(w.inward_normal, p.centre) - w.offset_m;
    const double s_along = dot(u, p.centre - w.from);
    if (std::abs(off) > kOnWallTolerance_m) {
      r.fail(t.get("centre"), Reader::join(path, "centre"),
             "panel is off its wall " + wall_name + " by " + Reader::fmt(off) + " m");
    }
    if (s_along - 0.5 * p.width_m < -kOnWallTolerance_m || s_along + 0.5 * p.width_m > len + kOnWallTolerance_m) {
      r.fail(t.get("centre"), Reader::join(path, "centre"), "panel extends beyond the ends of wall " + wall_name);
    }
    p.end_a = w.from + (s_along - 0.5 * p.width_m) * u;
    p.end_b = w.from + (s_along + 0.5 * p.width_m) * u;
    for (std::size_t j = 0; j < s.panels.size(); ++j) {
      const Panel& q = s.panels[j];
      if (q.wall != p.wall) continue;
      if (std::abs(along[j] - s_along) < 0.5 * (q.width_m + p.width_m) - kOnWallTolerance_m) {
        r.fail(t.get("centre"), Reader::join(path, "centre"), "panel overlaps " + Reader::index("panels", j));
      }
    }
    along.push_back(s_along);
    s.panels.push_back(p);
  }
}

void read_cameras(const Reader& r, const toml::table& root, Scenario& s) {
  const toml::array& cams = r.array(root, "", "cameras");
  if (cams.empty()) r.fail(&cams, "cameras", "need at least one camera");
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const std::string path = Reader::index("cameras", i);
    const toml::table& t = r.element_table(cams, i, "cameras");
    r.only_keys(t, path, {"heading_deg", "fov_deg", "width_px", "height_px", "range_m", "height_m"});
    Camera c;
    c.heading_rad = deg_to_rad(r.number(t, path, "heading_deg"));
    const double fov = r.positive(t, path, "fov_deg");
    if (fov >= 180.0) r.fail(t.get("fov_deg"), Reader::join(path, "fov_deg"), "a pinhole camera needs a field of view under 180 deg");
    c.fov_rad = deg_to_rad(fov);
    c.width_px = r.integer_in(t, path, "width_px", 1, 100'000'000);
    c.height_px = r.integer_in(t, path, "height_px", 1, 100'000'000);
    c.range_m = r.positive(t, path, "range_m");
    c.height_m = r.non_negative(t, path, "height_m");
    s.cameras.push_back(c);
  }
}

void read_robot(const Reader& r, const toml::table& root, Scenario& s) {
  const toml::table& t = r.table(root, "", "robot");
  r.only_keys(t, "robot", {"radius_m", "step_s", "max_moves", "actions"});
  s.robot_radius_m = r.positive(t, "robot", "radius_m");
  s.step_s = r.positive(t, "robot", "step_s");
  s.max_moves = r.integer_in(t, "robot", "max_moves", 1, 100'000'000);
  const toml::array& acts = r.array(t, "robot", "actions");
  if (acts.empty()) r.fail(&acts, "robot.actions", "need at least one action");
  for (std::size_t i = 0; i < acts.size(); ++i) {
    const std::string path = Reader::index("robot.actions", i);
    const toml::table& a = r.element_table(acts, i, "robot.actions");
    r.only_keys(a, path, {"name", "speed_mps", "turn_rate_rps"});
    s.actions.push_back({r.string(a, path, "name"), r.non_negative(a, path, "speed_mps"),
                         r.number(a, path, "turn_rate_rps")});
  }
  const Vec2 lo = s.min_corner();
  const Vec2 hi = s.max_corner();
  if (2.0 * s.robot_radius_m >= std::min(hi.x - lo.x, hi.y - lo.y)) {
    r.fail(t.get("radius_m"), "robot.radius_m", "the robot does not fit in the arena");
  }
}

void read_platform_and_starts(const Reader& r, const toml::table& root, Scenario& s) {
  const toml::table& p = r.table(root, "", "platform");
  r.only_keys(p, "platform", {"centre", "radius_m"});
  s.platform.centre = point(r, p, "platform", "centre");
  s.platform.radius_m = r.positive(p, "platform", "radius_m");
  if (s.clearance_m(s.platform.centre) <= 0.0) r.fail(p.get("centre"), "platform.centre", "outside the arena");

  const toml::table& st = r.table(root, "", "starts");
  r.only_keys(st, "starts", {"heading", "positions"});
  const std::string heading = r.string(st, "starts", "heading");
  std::optional<double> fixed_heading;
  if (heading != "face_centre") {
    try {
      std::size_t used = 0;
      fixed_heading = deg_to_rad(std::stod(heading, &used));
      if (used != heading.size()) throw std::invalid_argument(heading);
    } catch (const std::exception&) {
      r.fail(st.get("heading"), "starts.heading", "must be \"face_centre\" or a heading in degrees such as \"90\"");
    }
  }
  const toml::array& pos = r.array(st, "starts", "positions");
  if (pos.empty()) r.fail(&pos, "starts.positions", "need at least one start");
  const Vec2 c = s.centre();
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const std::string path = Reader::index("starts.positions", i);
    const Vec2 q = point(r, *pos.get(i), path);
    if (s.clearance_m(q) < s.robot_radius_m) {
      r.fail(pos.get(i), path, "start outside the arena (the robot's centre must be at least robot.radius_m inside)");
    }
    const double h = fixed_heading ? *fixed_heading : std::atan2(c.y - q.y, c.x - q.x);
    s.starts.push_back({q.x, q.y, h});
  }
}

void read_avoidance_noise_data(const Reader& r, const toml::table& root, Scenario& s) {
  const toml::table& a = r.table(root, "", "avoidance");
  r.only_keys(a, "avoidance", {"rule", "trigger_m", "away_deg", "sonar_max_range_m", "turn_increment_deg"});
  const std::string rule = r.string(a, "avoidance", "rule");
  if (rule == "sim_walls") {
    s.avoidance.rule = AvoidanceRule::kSimWalls;
  } else if (rule == "lab_sonar") {
    s.avoidance.rule = AvoidanceRule::kLabSonar;
  } else {
    r.fail(a.get("rule"), "avoidance.rule", "must be sim_walls or lab_sonar, got \"" + rule + "\"");
  }
  s.avoidance.trigger_m = r.positive(a, "avoidance", "trigger_m");
  const double away = r.non_negative(a, "avoidance", "away_deg");
  if (away >= 90.0) r.fail(a.get("away_deg"), "avoidance.away_deg", "must be under 90 deg");
  s.avoidance.away_rad = deg_to_rad(away);
  if (auto v = r.maybe_number(a, "avoidance", "sonar_max_range_m")) {
    if (!(*v > s.avoidance.trigger_m)) r.fail(a.get("sonar_max_range_m"), "avoidance.sonar_max_range_m", "must exceed trigger_m");
    s.avoidance.sonar_max_range_m = *v;
  }
  if (a.get("turn_increment_deg") != nullptr) s.avoidance.turn_increment_rad = deg_to_rad(r.positive(a, "avoidance", "turn_increment_deg"));

  if (const toml::node* n = root.get("noise")) {
    if (!n->is_table()) r.fail(n, "noise", "must be a table");
    r.only_keys(*n->as_table(), "noise", {"height_px"});
    s.height_noise_px = r.non_negative(*n->as_table(), "noise", "height_px");
  }

  const toml::table& d = r.table(root, "", "som_data");
  r.only_keys(d, "som_data", {"method", "count"});
  const std::string method = r.string(d, "som_data", "method");
  if (method == "random_poses") {
    s.som_data.method = SomDataMethod::kRandomPoses;
  } else if (method == "roaming") {
    s.som_data.method = SomDataMethod::kRoaming;
  } else {
    r.fail(d.get("method"), "som_data.method", "must be random_poses or roaming, got \"" + method + "\"");
  }
  s.som_data.count = r.integer_in(d, "som_data", "count", 1, 100'000'000);
}

Rgb read_rgb(const Reader& r, const toml::table& t, std::string_view path, std::string_view key) {
  const toml::node& n = r.need(t, path, key);
  const toml::array* a = n.as_array();
  const std::string where = Reader::join(path, key);
  if (a == nullptr || a->size() != 3) r.fail(&n, where, "must be a colour [r, g, b] of 0..255");
  std::array<std::uint8_t, 3> c{};
  for (std::size_t i = 0; i < 3; ++i) {
    auto v = a->get(i)->value_exact<std::int64_t>();
    if (!v || *v < 0 || *v > 255) r.fail(a->get(i), where, "must be a colour [r, g, b] of integers 0..255");
    c[i] = static_cast<std::uint8_t>(*v);
  }
  return {c[0], c[1], c[2]};
}

// [lo, hi] with lo <= hi, both finite and at least min_value.
std::pair<double, double> read_range(const Reader& r, const toml::table& t, std::string_view path, std::string_view key,
                                     double min_value) {
  const toml::node& n = r.need(t, path, key);
  const toml::array* a = n.as_array();
  const std::string where = Reader::join(path, key);
  if (a == nullptr || a->size() != 2) r.fail(&n, where, "must be a range [min, max]");
  const double lo = r.number(*a->get(0), where);
  const double hi = r.number(*a->get(1), where);
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi || lo < min_value) {
    r.fail(&n, where, "must be a range [min, max] with min <= max and min >= " + Reader::fmt(min_value));
  }
  return {lo, hi};
}

void read_render(const Reader& r, const toml::table& root, Scenario& s) {
  const toml::node* n = root.get("render");
  if (n == nullptr) return;
  if (!n->is_table()) r.fail(n, "render", "must be a table");
  const toml::table& t = *n->as_table();
  r.only_keys(t, "render", {"wall_height_m", "strip_height_m", "lens", "colours", "lighting"});
  RenderParams& p = s.render;
  if (t.get("wall_height_m") != nullptr) p.wall_height_m = r.positive(t, "render", "wall_height_m");
  if (t.get("strip_height_m") != nullptr) p.strip_height_m = r.non_negative(t, "render", "strip_height_m");
  for (const Panel& panel : s.panels) {
    if (panel.top_m + p.strip_height_m > p.wall_height_m) {
      r.fail(&t, "render.wall_height_m", "panels (with their strips) must fit below the top of the walls");
    }
  }
  if (const toml::node* ln = t.get("lens")) {
    if (!ln->is_table()) r.fail(ln, "render.lens", "must be a table");
    const toml::table& l = *ln->as_table();
    r.only_keys(l, "render.lens", {"k1", "k2", "p1", "p2", "k3"});
    auto coef = [&](std::string_view key) { return r.maybe_number(l, "render.lens", key).value_or(0.0); };
    p.lens = {coef("k1"), coef("k2"), coef("p1"), coef("p2"), coef("k3")};
  }
  if (const toml::node* cn = t.get("colours")) {
    if (!cn->is_table()) r.fail(cn, "render.colours", "must be a table");
    const toml::table& c = *cn->as_table();
    r.only_keys(c, "render.colours", {"blue", "green", "yellow", "red", "wall", "floor", "background", "strip", "platform"});
    const std::array<std::string_view, kColourCount> names{"blue", "green", "yellow", "red"};
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (c.get(names[i]) != nullptr) p.panel_rgb[i] = read_rgb(r, c, "render.colours", names[i]);
    }
    if (c.get("wall") != nullptr) p.wall_rgb = read_rgb(r, c, "render.colours", "wall");
    if (c.get("floor") != nullptr) p.floor_rgb = read_rgb(r, c, "render.colours", "floor");
    if (c.get("background") != nullptr) p.background_rgb = read_rgb(r, c, "render.colours", "background");
    if (c.get("strip") != nullptr) p.strip_rgb = read_rgb(r, c, "render.colours", "strip");
    if (c.get("platform") != nullptr) p.platform_rgb = read_rgb(r, c, "render.colours", "platform");
  }
  if (const toml::node* gn = t.get("lighting")) {
    if (!gn->is_table()) r.fail(gn, "render.lighting", "must be a table");
    const toml::table& g = *gn->as_table();
    r.only_keys(g, "render.lighting", {"exposure", "colour_temperature_k", "vignetting", "noise_sigma", "blur_sigma_px"});
    if (g.get("exposure") != nullptr) {
      std::tie(p.exposure_min, p.exposure_max) = read_range(r, g, "render.lighting", "exposure", 0.01);
    }
    if (g.get("colour_temperature_k") != nullptr) {
      std::tie(p.colour_temperature_min_k, p.colour_temperature_max_k) =
          read_range(r, g, "render.lighting", "colour_temperature_k", 1000.0);
    }
    if (g.get("vignetting") != nullptr) {
      p.vignetting = r.non_negative(g, "render.lighting", "vignetting");
      if (p.vignetting >= 1.0) r.fail(g.get("vignetting"), "render.lighting.vignetting", "must be under 1");
    }
    if (g.get("noise_sigma") != nullptr) p.noise_sigma = r.non_negative(g, "render.lighting", "noise_sigma");
    if (g.get("blur_sigma_px") != nullptr) p.blur_sigma_px = r.non_negative(g, "render.lighting", "blur_sigma_px");
  }
}

Scenario build(const toml::table& root, std::string source) {
  Reader r(source);
  r.only_keys(root, "", {"name", "assumptions", "walls", "panels", "platform", "starts", "cameras", "robot",
                         "avoidance", "noise", "som_data", "render"});
  Scenario s;
  s.source = source;
  s.name = r.string(root, "", "name");
  s.assumptions = r.maybe_strings(root, "", "assumptions");
  read_walls(r, root, s);
  read_panels(r, root, s);
  read_cameras(r, root, s);
  read_robot(r, root, s);
  read_platform_and_starts(r, root, s);
  read_avoidance_noise_data(r, root, s);
  read_render(r, root, s);
  return s;
}

}  // namespace

Scenario parse_scenario(std::string_view text, std::string_view source_name) {
  return build(files::parse_toml_text<ScenarioError>(text, source_name), std::string(source_name));
}

Scenario load_scenario(const std::filesystem::path& file) {
  return build(files::parse_toml_file<ScenarioError>(file), file.string());
}

}  // namespace wmaze::world
