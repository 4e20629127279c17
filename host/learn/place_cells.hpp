// Place cells (docs/learning.md §6): a grid of cells over the arena; the active one is the nearest to the position.
#pragma once

#include <stdexcept>

namespace wmaze::learn {

struct ArenaBounds {
  double x_min_m = 0.0;
  double x_max_m = 0.0;
  double y_min_m = 0.0;
  double y_max_m = 0.0;
  [[nodiscard]] double centre_x_m() const noexcept { return 0.5 * (x_min_m + x_max_m); }
  [[nodiscard]] double centre_y_m() const noexcept { return 0.5 * (y_min_m + y_max_m); }
};

class PlaceCells {
 public:
  // nx x ny cells, centres evenly spread: x_min + (i + 0.5) * width / nx (likewise y); cell = j * nx + i.
  PlaceCells(const ArenaBounds& bounds, int nx, int ny) : bounds_(bounds), nx_(nx), ny_(ny) {
    if (nx < 1 || ny < 1 || !(bounds.x_max_m > bounds.x_min_m) || !(bounds.y_max_m > bounds.y_min_m)) {
      throw std::invalid_argument("PlaceCells: need nx, ny >= 1 and a non-empty arena");
    }
  }
  [[nodiscard]] int count() const noexcept { return nx_ * ny_; }
  [[nodiscard]] double centre_x_m(int cell) const noexcept {
    return bounds_.x_min_m + ((cell % nx_) + 0.5) * (bounds_.x_max_m - bounds_.x_min_m) / nx_;
  }
  [[nodiscard]] double centre_y_m(int cell) const noexcept {
    return bounds_.y_min_m + ((cell / nx_) + 0.5) * (bounds_.y_max_m - bounds_.y_min_m) / ny_;
  }
  // The nearest cell centre (ties to the lowest index).
  [[nodiscard]] int cell(double x_m, double y_m) const noexcept {
    int best = 0;
    double best_d = 0.0;
    for (int c = 0; c < count(); ++c) {
      const double dx = x_m - centre_x_m(c);
      const double dy = y_m - centre_y_m(c);
      const double d = dx * dx + dy * dy;
      if (c == 0 || d < best_d) {
        best = c;
        best_d = d;
      }
    }
    return best;
  }
  // State of the conjunction SOM node x place cell.
  [[nodiscard]] int combined_state(int node, int cell) const noexcept { return node * count() + cell; }

 private:
  ArenaBounds bounds_;
  int nx_;
  int ny_;
};

}  // namespace wmaze::learn
