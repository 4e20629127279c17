// Foxglove channels, schemas and messages. The schemas are written here from the field lists of the Foxglove
// message schemas (foxglove.PoseInFrame, foxglove.SceneUpdate) and, for wmaze's own, from what the page shows.
#include "foxglove.hpp"

#include <cmath>

namespace wmaze::view::foxglove {

namespace {

using nlohmann::json;

json number() { return {{"type", "number"}}; }
json integer() { return {{"type", "integer"}}; }
json text() { return {{"type", "string"}}; }
json object(json properties) { return {{"type", "object"}, {"properties", std::move(properties)}}; }
json array_of(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }

json time_schema() { return object({{"sec", integer()}, {"nsec", integer()}}); }
json vector3() { return object({{"x", number()}, {"y", number()}, {"z", number()}}); }
json quaternion() { return object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}}); }
json pose_schema() { return object({{"position", vector3()}, {"orientation", quaternion()}}); }
json colour_schema() { return object({{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}}); }

json scene_update_schema() {
  const json line = object({{"type", integer()},
                            {"pose", pose_schema()},
                            {"thickness", number()},
                            {"scale_invariant", {{"type", "boolean"}}},
                            {"points", array_of(vector3())},
                            {"color", colour_schema()},
                            {"colors", array_of(colour_schema())},
                            {"indices", array_of(integer())}});
  const json cube = object({{"pose", pose_schema()}, {"size", vector3()}, {"color", colour_schema()}});
  const json cylinder = object({{"pose", pose_schema()},
                                {"size", vector3()},
                                {"bottom_scale", number()},
                                {"top_scale", number()},
                                {"color", colour_schema()}});
  const json arrow = object({{"pose", pose_schema()},
                             {"shaft_length", number()},
                             {"shaft_diameter", number()},
                             {"head_length", number()},
                             {"head_diameter", number()},
                             {"color", colour_schema()}});
  const json entity = object({{"timestamp", time_schema()},
                              {"frame_id", text()},
                              {"id", text()},
                              {"lifetime", time_schema()},
                              {"frame_locked", {{"type", "boolean"}}},
                              {"metadata", array_of(object({{"key", text()}, {"value", text()}}))},
                              {"arrows", array_of(arrow)},
                              {"cubes", array_of(cube)},
                              {"spheres", array_of(cube)},
                              {"cylinders", array_of(cylinder)},
                              {"lines", array_of(line)},
                              {"triangles", {{"type", "array"}}},
                              {"texts", {{"type", "array"}}},
                              {"models", {{"type", "array"}}}});
  return object({{"deletions", array_of(object({{"timestamp", time_schema()}, {"type", integer()}, {"id", text()}}))},
                 {"entities", array_of(entity)}});
}

struct ChannelInfo {
  Channel id;
  const char* topic;
  const char* schema_name;
  json schema;
};

const std::vector<ChannelInfo>& channels() {
  static const std::vector<ChannelInfo> list = {
      {Channel::pose, "/wmaze/robot_pose", "foxglove.PoseInFrame",
       object({{"timestamp", time_schema()}, {"frame_id", text()}, {"pose", pose_schema()}})},
      {Channel::scene, "/wmaze/scene", "foxglove.SceneUpdate", scene_update_schema()},
      {Channel::learning, "/wmaze/learning", "wmaze.EpisodeResult",
       object({{"timestamp", time_schema()},
               {"trial", integer()},
               {"phase", text()},
               {"episode", integer()},
               {"start", integer()},
               {"moves", integer()},
               {"found", {{"type", "boolean"}}},
               {"goal_segment", integer()},
               {"running_mean_moves", number()},
               {"episodes_done", integer()}})},
      {Channel::perception, "/wmaze/perception", "wmaze.BlobVector",
       object({{"timestamp", time_schema()}, {"bins_per_camera", integer()}, {"heights_px", array_of(number())}})},
      {Channel::som, "/wmaze/learner", "wmaze.LearnerState",
       object({{"timestamp", time_schema()},
               {"trial", integer()},
               {"phase", text()},
               {"episode", integer()},
               {"step", integer()},
               {"node", integer()},
               {"action", integer()},
               {"greedy_action", array_of(integer())},
               {"greedy_value", array_of(number())}})},
      {Channel::links, "/wmaze/links", "wmaze.LinkState",
       object({{"timestamp", time_schema()},
               {"frames", integer()},
               {"pioneer_frames", integer()},
               {"ir_frames", integer()},
               {"rejected_bytes", integer()},
               {"reconnects", integer()},
               {"sonar_m", array_of({{"type", {"number", "null"}}})},
               {"ir_platform", {{"type", "boolean"}}},
               {"ir_events", integer()}})},
      {Channel::camera, "/wmaze/camera", "foxglove.CompressedImage",
       object({{"timestamp", time_schema()},
               {"frame_id", text()},
               {"data", {{"type", "string"}, {"contentEncoding", "base64"}}},
               {"format", text()}})},
  };
  return list;
}

json stamp(std::uint64_t ns) {
  return {{"sec", ns / 1000000000ULL}, {"nsec", ns % 1000000000ULL}};
}
json point(double x, double y, double z = 0.0) { return {{"x", x}, {"y", y}, {"z", z}}; }
json yaw(double heading_rad) {
  return {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(heading_rad / 2.0)}, {"w", std::cos(heading_rad / 2.0)}};
}
json at(double x, double y, double z, double heading_rad = 0.0) {
  return {{"position", point(x, y, z)}, {"orientation", yaw(heading_rad)}};
}
json rgba(double r, double g, double b, double a = 1.0) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }
json colour_of(const std::string& name) {
  if (name == "blue") return rgba(0.12, 0.27, 0.67);
  if (name == "green") return rgba(0.16, 0.55, 0.24);
  if (name == "yellow") return rgba(0.88, 0.78, 0.16);
  if (name == "red") return rgba(0.71, 0.14, 0.14);
  return rgba(0.5, 0.5, 0.5);
}
const char* phase_name(int phase) { return phase == 0 ? "untrained" : phase == 2 ? "evaluation" : "training"; }

json entity(const std::string& id, std::uint64_t ns) {
  return {{"timestamp", stamp(ns)}, {"frame_id", "arena"}, {"id", id},        {"lifetime", stamp(0)},
          {"frame_locked", false},  {"metadata", json::array()}, {"arrows", json::array()},
          {"cubes", json::array()}, {"spheres", json::array()},  {"cylinders", json::array()},
          {"lines", json::array()}, {"triangles", json::array()}, {"texts", json::array()},
          {"models", json::array()}};
}
json line_strip(const json& points, const json& colour, double thickness, int type = 0) {
  return {{"type", type},           {"pose", at(0, 0, 0)}, {"thickness", thickness}, {"scale_invariant", false},
          {"points", points},       {"color", colour},     {"colors", json::array()}, {"indices", json::array()}};
}

}  // namespace

json server_info(const std::string& name) {
  return {{"op", "serverInfo"},
          {"name", name},
          {"capabilities", json::array()},
          {"supportedEncodings", {"json"}},
          {"metadata", {{"program", "wmaze"}}}};
}

namespace {
bool learner_channel(std::uint32_t id) {
  return id == static_cast<std::uint32_t>(Channel::learning) || id == static_cast<std::uint32_t>(Channel::perception) ||
         id == static_cast<std::uint32_t>(Channel::som);
}
}  // namespace

json advertise(bool with_links, bool with_images, bool with_learner) {
  json list = json::array();
  for (const ChannelInfo& c : channels()) {
    if (c.id == Channel::links && !with_links) continue;
    if (c.id == Channel::camera && !with_images) continue;
    if (!with_learner && learner_channel(static_cast<std::uint32_t>(c.id))) continue;
    list.push_back({{"id", static_cast<std::uint32_t>(c.id)},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema.dump()},
                    {"schemaEncoding", "jsonschema"}});
  }
  return {{"op", "advertise"}, {"channels", list}};
}

bool known_channel(std::uint32_t id, bool with_links, bool with_images, bool with_learner) {
  if (id == static_cast<std::uint32_t>(Channel::links) && !with_links) return false;
  if (id == static_cast<std::uint32_t>(Channel::camera) && !with_images) return false;
  if (!with_learner && learner_channel(id)) return false;
  for (const ChannelInfo& c : channels()) {
    if (static_cast<std::uint32_t>(c.id) == id) return true;
  }
  return false;
}

std::string pose_message(const LiveSample& s, std::uint64_t ns) {
  return json{{"timestamp", stamp(ns)}, {"frame_id", "arena"}, {"pose", at(s.pose.x_m, s.pose.y_m, 0.0, s.pose.heading_rad)}}
      .dump();
}

std::string scene_message(const json& scene, const LiveSample* s, const std::vector<std::vector<TrailPoint>>& recent,
                          std::uint64_t ns) {
  json entities = json::array();
  json arena = entity("arena", ns);
  json wall_points = json::array();
  for (const json& w : scene["walls"]) wall_points.push_back(point(w["from"][0], w["from"][1]));
  arena["lines"].push_back(line_strip(wall_points, rgba(0.2, 0.2, 0.2), 0.05, 1));
  for (const json& p : scene["panels"]) {
    const double ax = p["a"][0];
    const double ay = p["a"][1];
    const double bx = p["b"][0];
    const double by = p["b"][1];
    const double bottom = p["bottom_m"];
    const double top = p["top_m"];
    const double width = std::hypot(bx - ax, by - ay);
    arena["cubes"].push_back({{"pose", at((ax + bx) / 2, (ay + by) / 2, (bottom + top) / 2, std::atan2(by - ay, bx - ax))},
                              {"size", point(width, 0.04, top - bottom)},
                              {"color", colour_of(p["colour"])}});
  }
  for (const json& st : scene["starts"]) {
    arena["spheres"].push_back({{"pose", at(st[0], st[1], 0.05)}, {"size", point(0.15, 0.15, 0.15)}, {"color", rgba(0.3, 0.3, 0.3)}});
  }
  entities.push_back(arena);
  json platform = entity("platform", ns);
  const double radius = scene["platform"]["radius_m"];
  const double px = s != nullptr ? s->platform_x_m : static_cast<double>(scene["platform"]["centre"][0]);
  const double py = s != nullptr ? s->platform_y_m : static_cast<double>(scene["platform"]["centre"][1]);
  platform["cylinders"].push_back({{"pose", at(px, py, 0.01)},
                                   {"size", point(2 * radius, 2 * radius, 0.02)},
                                   {"bottom_scale", 1.0},
                                   {"top_scale", 1.0},
                                   {"color", rgba(0.6, 0.6, 0.65, 0.8)}});
  entities.push_back(platform);
  json trails = entity("trails", ns);
  for (std::size_t i = 0; i < recent.size(); ++i) {
    json pts = json::array();
    for (const TrailPoint& p : recent[i]) pts.push_back(point(p.x_m, p.y_m, 0.02));
    const double fade = 0.15 + 0.5 * static_cast<double>(i + 1) / static_cast<double>(recent.size());
    trails["lines"].push_back(line_strip(pts, rgba(0.1, 0.3, 0.9, fade), 0.02));
  }
  if (s != nullptr && !s->trail.empty()) {
    json pts = json::array();
    for (const TrailPoint& p : s->trail) pts.push_back(point(p.x_m, p.y_m, 0.03));
    trails["lines"].push_back(line_strip(pts, rgba(0.9, 0.2, 0.1), 0.04));
  }
  entities.push_back(trails);
  if (s != nullptr) {
    json robot = entity("robot", ns);
    const double r = scene["robot_radius_m"];
    robot["cylinders"].push_back({{"pose", at(s->pose.x_m, s->pose.y_m, 0.15)},
                                  {"size", point(2 * r, 2 * r, 0.3)},
                                  {"bottom_scale", 1.0},
                                  {"top_scale", 1.0},
                                  {"color", rgba(0.85, 0.35, 0.1)}});
    robot["arrows"].push_back({{"pose", at(s->pose.x_m, s->pose.y_m, 0.32, s->pose.heading_rad)},
                               {"shaft_length", r},
                               {"shaft_diameter", 0.05},
                               {"head_length", 0.15},
                               {"head_diameter", 0.12},
                               {"color", rgba(0.1, 0.1, 0.1)}});
    entities.push_back(robot);
  }
  return json{{"deletions", json::array()}, {"entities", entities}}.dump();
}

std::string learning_message(const EpisodeRow& row, double running_mean, std::size_t episodes_done, std::uint64_t ns) {
  return json{{"timestamp", stamp(ns)},
              {"trial", row.trial},
              {"phase", phase_name(row.phase)},
              {"episode", row.episode},
              {"start", row.start_index},
              {"moves", row.moves},
              {"found", row.found},
              {"goal_segment", row.goal_segment},
              {"running_mean_moves", running_mean},
              {"episodes_done", episodes_done}}
      .dump();
}

std::string perception_message(const LiveSample& s, int bins_per_camera, std::uint64_t ns) {
  return json{{"timestamp", stamp(ns)}, {"bins_per_camera", bins_per_camera}, {"heights_px", s.perception}}.dump();
}

std::string som_message(const LiveSample& s, std::uint64_t ns) {
  return json{{"timestamp", stamp(ns)}, {"trial", s.trial},   {"phase", phase_name(s.phase)},
              {"episode", s.episode},    {"step", s.step},     {"node", s.node},
              {"action", s.action},      {"greedy_action", s.greedy}, {"greedy_value", s.value}}
      .dump();
}

std::string links_message(const LinkCounters& l, std::uint64_t ns) {
  json sonar = json::array();
  for (const float r : l.sonar_m) sonar.push_back(std::isfinite(r) ? json(r) : json(nullptr));  // null: no echo yet
  return json{{"timestamp", stamp(ns)},          {"frames", l.frames},         {"pioneer_frames", l.pioneer_frames},
              {"ir_frames", l.ir_frames},        {"rejected_bytes", l.rejected}, {"reconnects", l.reconnects},
              {"sonar_m", sonar},                {"ir_platform", l.ir == 1},   {"ir_events", l.ir_events}}
      .dump();
}

std::string camera_message(int camera, const std::string& jpeg_base64, std::uint64_t ns) {
  return json{{"timestamp", stamp(ns)}, {"frame_id", "camera" + std::to_string(camera)}, {"data", jpeg_base64}, {"format", "jpeg"}}
      .dump();
}

std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      v = (v << 8U) | (k < n ? static_cast<std::uint8_t>(bytes[i + k]) : 0U);
    }
    for (std::size_t k = 0; k < 4; ++k) {
      out.push_back(k <= n ? kDigits[(v >> (18U - 6U * k)) & 0x3FU] : '=');
    }
  }
  return out;
}

std::string message_data(std::uint32_t subscription, std::uint64_t ns, std::string_view payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back(static_cast<char>(1));
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((subscription >> (8 * i)) & 0xFFU));
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((ns >> (8 * i)) & 0xFFU));
  out.append(payload);
  return out;
}

}  // namespace wmaze::view::foxglove
