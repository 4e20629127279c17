// wmaze sweep's grid.
#include "run/sweep_grid.hpp"

#include <sstream>
#include <stdexcept>

namespace wmaze::app {

std::vector<Axis> parse_grid(const std::vector<std::string>& specs) {
  std::vector<Axis> axes;
  for (const std::string& spec : specs) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) {
      throw UsageError("--grid " + spec + ": expected NAME=V1,V2,...");
    }
    Axis a{spec.substr(0, eq), {}};
    std::stringstream vs(spec.substr(eq + 1));
    for (std::string v; std::getline(vs, v, ',');) {
      if (v.empty()) throw UsageError("--grid " + spec + ": empty value");
      a.values.push_back(v);
    }
    RunOptions probe;
    for (const std::string& v : a.values) {
      try {
        set_parameter(probe, a.name, v);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--grid: ") + e.what());
      }
    }
    axes.push_back(std::move(a));
  }
  return axes;
}

std::vector<GridPoint> expand_grid(const RunOptions& base, const std::vector<Axis>& axes) {
  std::size_t points = 1;
  for (const Axis& ax : axes) points *= ax.values.size();
  std::vector<GridPoint> grid;
  grid.reserve(points);
  for (std::size_t i = 0; i < points; ++i) {
    GridPoint pt{base, {}, {}};
    std::size_t rest = i;
    for (auto ax = axes.rbegin(); ax != axes.rend(); ++ax) {
      const std::string& v = ax->values[rest % ax->values.size()];
      rest /= ax->values.size();
      set_parameter(pt.options, ax->name, v);
      pt.values.insert(pt.values.begin(), v);
    }
    for (std::size_t k = 0; k < axes.size(); ++k) pt.slug += (k ? "-" : "") + axes[k].name + pt.values[k];
    grid.push_back(std::move(pt));
  }
  return grid;
}

}  // namespace wmaze::app
