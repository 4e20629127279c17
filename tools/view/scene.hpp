// What the page and Foxglove draw of the arena that does not change while a run goes on: the walls, panels,
// starts, platform, sonar ring and cameras of the scenario, as JSON.
#pragma once

#include <nlohmann/json.hpp>

#include "sim/world/scenario.hpp"

namespace wmaze::view {

// Walls, panels (colour, ends), platform, starts, robot radius, bounds, cameras: arena frame, metres.
[[nodiscard]] nlohmann::json scene_json(const world::Scenario& scenario);

}  // namespace wmaze::view
