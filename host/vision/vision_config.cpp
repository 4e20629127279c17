// Loads a vision config (toml++): every error names the file, the line and the key.
#include "vision_config.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <toml++/toml.h>

#include "files/toml_reader.hpp"

namespace wmaze::vision {

VisionConfig default_vision_config() {
  VisionConfig c;
  auto rule = [](double h_lo, double h_hi, double s_min, double v_min, std::array<bool, 3> dom, double margin) {
    ColourRule r;
    r.hue_min_deg = h_lo;
    r.hue_max_deg = h_hi;
    r.saturation_min = s_min;
    r.value_min = v_min;
    r.value_max = 1.0;
    r.dominant = dom;
    r.rgb_margin = margin;
    return r;
  };
  c.rules[0] = rule(195.0, 255.0, 0.45, 0.16, {true, false, false}, 25.0);  // blue: B beats G, R
  c.rules[1] = rule(85.0, 170.0, 0.40, 0.16, {false, true, false}, 25.0);   // green: G beats B, R
  c.rules[2] = rule(30.0, 75.0, 0.50, 0.30, {false, true, true}, 60.0);     // yellow: R and G beat B
  c.rules[3] = rule(335.0, 20.0, 0.50, 0.16, {false, false, true}, 40.0);   // red: R beats G, B
  return c;
}

namespace {

using Reader = files::TomlReader<VisionConfigError>;

void read_rule(const Reader& r, const toml::table& t, const std::string& path, ColourRule& rule) {
  r.only_keys(t, path, {"hue_deg", "saturation_min", "value_min", "value_max", "dominant", "rgb_margin"});
  if (const toml::node* n = t.get("hue_deg")) {
    const toml::array* a = n->as_array();
    const std::string key = Reader::join(path, "hue_deg");
    if (a == nullptr || a->size() != 2) r.fail(n, key, "must be [min, max] in degrees (min > max wraps through 0)");
    const double lo = r.number(*a->get(0), key);
    const double hi = r.number(*a->get(1), key);
    if (!(lo >= 0.0 && lo <= 360.0 && hi >= 0.0 && hi <= 360.0)) r.fail(n, key, "hues must be in [0, 360]");
    rule.hue_min_deg = lo;
    rule.hue_max_deg = hi;
  }
  r.maybe_number_in(t, path, "saturation_min", 0.0, 1.0, rule.saturation_min);
  r.maybe_number_in(t, path, "value_min", 0.0, 1.0, rule.value_min);
  r.maybe_number_in(t, path, "value_max", 0.0, 1.0, rule.value_max);
  if (rule.value_min > rule.value_max) r.fail(t.get("value_min"), Reader::join(path, "value_min"), "must not exceed value_max");
  if (const toml::node* n = t.get("dominant")) {
    auto s = n->value_exact<std::string>();
    const std::string key = Reader::join(path, "dominant");
    if (!s || s->empty() || s->size() > 2) r.fail(n, key, "must name one or two channels, e.g. \"b\" or \"rg\"");
    std::array<bool, 3> dom{};
    for (char ch : *s) {
      const std::size_t i = ch == 'b' ? 0 : ch == 'g' ? 1 : ch == 'r' ? 2 : 3;
      if (i == 3 || dom[i]) r.fail(n, key, "must name one or two distinct channels of r, g, b, got \"" + *s + "\"");
      dom[i] = true;
    }
    rule.dominant = dom;
  }
  r.maybe_number_in(t, path, "rgb_margin", -255.0, 255.0, rule.rgb_margin);
}

VisionConfig build(const toml::table& root, const std::string& source) {
  Reader r(source);
  VisionConfig c = default_vision_config();
  c.source = source;
  r.only_keys(root, "", {"pipeline", "geometry", "bins", "colours"});
  if (const toml::table* p = r.maybe_table(root, "", "pipeline")) {
    r.only_keys(*p, "pipeline", {"median_passes", "median_ksize", "side_rows", "min_width_px", "max_gap_px", "strip_width_px"});
    r.maybe_integer_in(*p, "pipeline", "median_passes", 0, 20, c.median_passes);
    r.maybe_integer_in(*p, "pipeline", "median_ksize", 3, 7, c.median_ksize);
    if (c.median_ksize % 2 == 0) r.fail(p->get("median_ksize"), "pipeline.median_ksize", "must be odd (3, 5 or 7)");
    r.maybe_integer_in(*p, "pipeline", "side_rows", 1, 100, c.side_rows);
    r.maybe_integer_in(*p, "pipeline", "min_width_px", 1, 1000, c.min_width_px);
    r.maybe_integer_in(*p, "pipeline", "max_gap_px", 0, 100, c.max_gap_px);
    r.maybe_integer_in(*p, "pipeline", "strip_width_px", 1, 100, c.strip_width_px);
  }
  if (const toml::table* g = r.maybe_table(root, "", "geometry")) {
    r.only_keys(*g, "geometry", {"camera_height_m", "panel_top_m", "panel_bottom_m"});
    r.maybe_number_in(*g, "geometry", "camera_height_m", 0.0, 100.0, c.camera_height_m);
    r.maybe_number_in(*g, "geometry", "panel_top_m", 0.0, 100.0, c.panel_top_m);
    r.maybe_number_in(*g, "geometry", "panel_bottom_m", 0.0, 100.0, c.panel_bottom_m);
    if (!(c.panel_top_m > c.camera_height_m && c.camera_height_m >= c.panel_bottom_m)) {
      r.fail(g, "geometry", "need panel_bottom_m <= camera_height_m < panel_top_m (the panels cross the horizon)");
    }
  }
  const std::array<std::string_view, kPanelColours> names{"blue", "green", "yellow", "red"};
  if (const toml::table* b = r.maybe_table(root, "", "bins")) {
    r.only_keys(*b, "bins", {"blue", "green", "yellow", "red"});
    for (std::size_t i = 0; i < names.size(); ++i) r.maybe_integer_in(*b, "bins", names[i], 0, 64, c.bins[i]);
  }
  if (const toml::table* cs = r.maybe_table(root, "", "colours")) {
    r.only_keys(*cs, "colours", {"blue", "green", "yellow", "red"});
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string path = "colours." + std::string(names[i]);
      if (const toml::table* t = r.maybe_table(*cs, "colours", names[i])) read_rule(r, *t, path, c.rules[i]);
    }
  }
  return c;
}

}  // namespace

VisionConfig parse_vision_config(std::string_view text, std::string_view source_name) {
  return build(files::parse_toml_text<VisionConfigError>(text, source_name), std::string(source_name));
}

VisionConfig load_vision_config(const std::filesystem::path& file) {
  return build(files::parse_toml_file<VisionConfigError>(file), file.string());
}

}  // namespace wmaze::vision
