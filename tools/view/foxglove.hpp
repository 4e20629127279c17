// The Foxglove WebSocket protocol's side of the view (subprotocol foxglove.websocket.v1): the channels the server
// advertises, their JSON schemas, and their messages, JSON-encoded, built from the same state the page gets.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "store.hpp"

namespace wmaze::view::foxglove {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

enum class Channel : std::uint32_t { pose = 1, scene = 2, learning = 3, perception = 4, som = 5, links = 6, camera = 7 };

// {"op":"serverInfo",...} and {"op":"advertise","channels":[...]}.
[[nodiscard]] nlohmann::json server_info(const std::string& name);
// with_links: also the link channel (runs over serial links: sim-run, run, reproduce --sil); with_images: the
// camera channel (rendered runs); with_learner false: not the learning, perception and learner channels (a stream
// with no learner: wmaze-sim's).
[[nodiscard]] nlohmann::json advertise(bool with_links, bool with_images = false, bool with_learner = true);
[[nodiscard]] bool known_channel(std::uint32_t id, bool with_links, bool with_images = false, bool with_learner = true);

// Message payloads (JSON text), each after its channel's schema.
[[nodiscard]] std::string pose_message(const LiveSample& s, std::uint64_t stamp_ns);
// The arena (walls, panels, starts), the platform, the robot and the trails as scene entities.
[[nodiscard]] std::string scene_message(const nlohmann::json& scene, const LiveSample* s,
                                        const std::vector<std::vector<TrailPoint>>& recent, std::uint64_t stamp_ns);
[[nodiscard]] std::string learning_message(const EpisodeRow& row, double running_mean, std::size_t episodes_done,
                                           std::uint64_t stamp_ns);
[[nodiscard]] std::string perception_message(const LiveSample& s, int bins_per_camera, std::uint64_t stamp_ns);
[[nodiscard]] std::string som_message(const LiveSample& s, std::uint64_t stamp_ns);
[[nodiscard]] std::string links_message(const LinkCounters& l, std::uint64_t stamp_ns);
// foxglove.CompressedImage: one camera's JPEG (base64 in JSON), frame "cameraN".
[[nodiscard]] std::string camera_message(int camera, const std::string& jpeg_base64, std::uint64_t stamp_ns);
[[nodiscard]] std::string base64(std::string_view bytes);

// A binary MESSAGE_DATA frame: opcode 1, subscription id (uint32 LE), timestamp in ns (uint64 LE), payload.
[[nodiscard]] std::string message_data(std::uint32_t subscription, std::uint64_t stamp_ns, std::string_view payload);

}  // namespace wmaze::view::foxglove
