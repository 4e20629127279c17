// The cameras as blob finders (pinhole) and the perceptual vector they make (§3.1, §3.5).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "geometry.hpp"
#include "scenario.hpp"

namespace wmaze::world {

inline constexpr int kMaxPanels = 64;

// One panel as one camera sees it: the bounding box of its visible part, in pixels.
struct Blob {
  int panel = 0;  // index into Scenario::panels
  Colour colour = Colour::kBlue;
  double left_px = 0.0;  // image columns, 0 at the left edge, clipped to [0, width]
  double right_px = 0.0;
  int top_px = 0;  // image rows, 0 at the top, clipped and rounded
  int bottom_px = 0;
  double depth_m = 0.0;  // along the optical axis, at the nearest visible point
  [[nodiscard]] int height_px() const { return bottom_px - top_px; }
};

// Pinhole blob finders at the robot centre, square pixels, focal length from the horizontal FOV.
// A panel's blob spans the columns of its visible part; its top and bottom are those at the nearest
// visible point (height = focal * (top - bottom) / depth), clipped to the image and rounded to whole
// pixels. Blobs under 1 px wide, with no height left, or farther than the range are dropped.
// Perceptual vector: per camera, one bin per panel grouped by colour (blue, green, yellow, red, as many
// bins as the scenario has panels of that colour); panels taken left to right go into the first
// empty bin of their colour. Cameras are concatenated in the scenario's order (the shipped files
// list them left to right).
class BlobFinder {
 public:
  explicit BlobFinder(const Scenario& scenario);

  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] int camera_count() const { return static_cast<int>(cameras_.size()); }

  // The blobs camera `camera` sees at the pose, left to right; returns how many (at most kMaxPanels).
  int blobs(const Pose& pose, int camera, Blob* out) const;
  // Writes the perceptual vector (size() floats) into out; no allocation.
  void perceive(const Pose& pose, float* out) const;
  // The same with the heading's std::cos and std::sin given (the world keeps them from the last move).
  void perceive(const Pose& pose, double cos_h, double sin_h, float* out) const;

 private:
  struct PanelGeo {  // a panel as an interval along its wall
    double s_a_m;
    double s_b_m;
    double top_m;
    double bottom_m;
    int colour;
    int index;  // in Scenario::panels
  };
  struct WallGeo {
    Vec2 from;
    Vec2 dir;  // unit, from -> to
    double length_m;
    int first_panel;  // this wall's panels in panels_, sorted along the wall
    int panel_count;
  };
  struct CameraGeo {
    double cos_off;
    double sin_off;
    double tan_half;
    double focal_px;
    double width_px;
    double height_px;
    double range2_m2;
    double height_m;
  };
  // One visible wall: its visible interval and the linear depth/lateral functions along it.
  struct WallView {
    double s_lo;
    double s_hi;
    double z0, dz, x0, dx;
    int wall;
  };
  // Calls emit(const PanelGeo&, left_px, right_px, top_px, bottom_px, depth_m) left to right.
  template <class Emit>
  void scan(const Pose& pose, double cos_h, double sin_h, const CameraGeo& cam, Emit&& emit) const;

  std::vector<PanelGeo> panels_;
  std::vector<WallGeo> walls_;
  std::vector<CameraGeo> cameras_;
  std::array<int, kColourCount> colour_offset_{};
  std::array<int, kColourCount> colour_bins_{};
  int bins_per_camera_ = 0;
  int size_ = 0;
};

}  // namespace wmaze::world
