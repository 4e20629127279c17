// Formatting of results for the terminal.
#include "report/report.hpp"

#include <cstdio>

#include "sim/world/kinematics.hpp"

namespace wmaze::app {

std::string moves_with_ci(const experiment::PhaseSummary& s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f [%.1f, %.1f]", s.mean_moves, s.ci95_low, s.ci95_high);
  return buf;
}

std::string moves_pm(const experiment::PhaseSummary& s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f±%.1f", s.mean_moves, 0.5 * (s.ci95_high - s.ci95_low));
  return buf;
}

std::string not_found(const experiment::PhaseSummary& s) {
  return std::to_string(s.not_found) + "/" + std::to_string(s.episodes);
}

std::string floor_text(const world::Scenario& s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f moves (", world::floor_mean_moves(s));
  std::string out = buf;
  const double step = world::longest_move_m(s);
  for (std::size_t i = 0; i < s.starts.size(); ++i) {
    if (i > 0) out += ' ';
    out += std::to_string(world::floor_moves({s.starts[i].x_m, s.starts[i].y_m}, s.platform.centre,
                                             s.platform.radius_m, step));
  }
  return out + " from the starts; no learner does better)";
}

double floor_mean_over(const world::Scenario& s, const std::vector<experiment::StartPoint>& starts) {
  if (starts.empty()) return 0.0;
  const double step = world::longest_move_m(s);
  double sum = 0.0;
  for (const auto& st : starts) {
    sum += world::floor_moves({st.x_m, st.y_m}, s.platform.centre, s.platform.radius_m, step);
  }
  return sum / static_cast<double>(starts.size());
}

nlohmann::json floor_json(const world::Scenario& s) {
  nlohmann::json per = nlohmann::json::array();
  const double step = world::longest_move_m(s);
  for (const world::Pose& st : s.starts) {
    per.push_back(world::floor_moves({st.x_m, st.y_m}, s.platform.centre, s.platform.radius_m, step));
  }
  return {{"per_start", per}, {"mean", world::floor_mean_moves(s)}};
}

}  // namespace wmaze::app
