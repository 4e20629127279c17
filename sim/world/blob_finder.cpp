// Pinhole projection of the wall panels into each camera, and the perceptual vector they form.
#include "blob_finder.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

namespace wmaze::world {

// Seen from inside a convex arena, each wall's panels appear in the image in the reverse order of their
// position along the (counter-clockwise) wall, and the walls themselves appear in clockwise order. So
// clipping each wall once per camera to the field of view gives every panel's visible part as an
// interval along its wall, and the blobs come out left to right without sorting.

BlobFinder::BlobFinder(const Scenario& scenario) {
  assert(scenario.panels.size() <= static_cast<std::size_t>(kMaxPanels));
  for (std::size_t w = 0; w < scenario.walls.size(); ++w) {
    const Wall& wall = scenario.walls[w];
    const Vec2 d = wall.to - wall.from;
    const double len = norm(d);
    WallGeo g{wall.from, (1.0 / len) * d, len, static_cast<int>(panels_.size()), 0};
    for (std::size_t i = 0; i < scenario.panels.size(); ++i) {
      const Panel& p = scenario.panels[i];
      if (p.wall != static_cast<int>(w)) continue;
      panels_.push_back({dot(g.dir, p.end_a - wall.from), dot(g.dir, p.end_b - wall.from), p.top_m, p.bottom_m,
                         static_cast<int>(p.colour), static_cast<int>(i)});
      ++g.panel_count;
    }
    std::sort(panels_.begin() + g.first_panel, panels_.end(),
              [](const PanelGeo& a, const PanelGeo& b) { return a.s_a_m < b.s_a_m; });
    walls_.push_back(g);
  }
  for (const Camera& c : scenario.cameras) {
    const double tan_half = std::tan(0.5 * c.fov_rad);
    cameras_.push_back({std::cos(c.heading_rad), std::sin(c.heading_rad), tan_half,
                        0.5 * static_cast<double>(c.width_px) / tan_half, static_cast<double>(c.width_px),
                        static_cast<double>(c.height_px), c.range_m * c.range_m, c.height_m});
  }
  colour_bins_ = scenario.bins_per_colour();
  int off = 0;
  for (int c = 0; c < kColourCount; ++c) {
    colour_offset_[static_cast<std::size_t>(c)] = off;
    off += colour_bins_[static_cast<std::size_t>(c)];
  }
  bins_per_camera_ = off;
  size_ = bins_per_camera_ * static_cast<int>(cameras_.size());
}

namespace {
// Narrows [lo, hi] within [0, length] to where c + k s >= 0 (linear in s); false when that is nowhere.
// Divides only when the line crosses zero inside the wall.
inline bool keep_non_negative(double c, double k, double length, double& lo, double& hi) {
  const double end = c + k * length;
  if (c < 0.0) {
    if (end < 0.0) return false;
    lo = std::max(lo, -c / k);
  } else if (end < 0.0) {
    hi = std::min(hi, -c / k);
  }
  return true;
}
}  // namespace

template <class Emit>
void BlobFinder::scan(const Pose& pose, double cos_h, double sin_h, const CameraGeo& cam, Emit&& emit) const {
  const Vec2 forward{cos_h * cam.cos_off - sin_h * cam.sin_off, sin_h * cam.cos_off + cos_h * cam.sin_off};
  const Vec2 left{-forward.y, forward.x};
  const double t = cam.tan_half;
  const double cx = 0.5 * cam.width_px;
  const double cy = 0.5 * cam.height_px;
  const Vec2 p{pose.x_m, pose.y_m};
  constexpr int kMaxWalls = 16;
  WallView views[kMaxWalls];
  bool visible[kMaxWalls];
  const int n_walls = static_cast<int>(walls_.size());
  int n_visible = 0;
  for (int w = 0; w < n_walls; ++w) {
    const WallGeo& g = walls_[static_cast<std::size_t>(w)];
    const Vec2 r = g.from - p;
    WallView& v = views[w];
    v = {0.0, g.length_m, dot(forward, r), dot(forward, g.dir), dot(left, r), dot(left, g.dir), w};
    // The field of view is the wedge x <= t z and -x <= t z (z along the axis, x to the left); with a
    // FOV under 180 deg it lies in front of the camera, so no near plane is needed.
    visible[w] = keep_non_negative(t * v.z0 - v.x0, t * v.dz - v.dx, g.length_m, v.s_lo, v.s_hi) &&
                 keep_non_negative(t * v.z0 + v.x0, t * v.dz + v.dx, g.length_m, v.s_lo, v.s_hi) && v.s_lo < v.s_hi;
    n_visible += visible[w] ? 1 : 0;
  }
  if (n_visible == 0) return;
  // The wedge meets the boundary in one connected arc, so the visible walls are a contiguous run; left
  // to right is clockwise, i.e. decreasing index. The leftmost is the visible wall whose successor is not.
  int first = -1;
  for (int w = 0; w < n_walls && first < 0; ++w) {
    if (visible[w] && !visible[w + 1 == n_walls ? 0 : w + 1]) first = w;  // no integer division in the hot path
  }
  if (first < 0) {  // every wall in view (only possible for few walls): the one holding the left edge
    double best_u = 0.0;
    for (int w = 0; w < n_walls; ++w) {
      const WallView& v = views[w];
      const double z_hi = v.z0 + v.s_hi * v.dz;
      const double u = z_hi > 0.0 ? cx - cam.focal_px * (v.x0 + v.s_hi * v.dx) / z_hi : 0.0;
      if (first < 0 || u < best_u) {
        first = w;
        best_u = u;
      }
    }
  }
  int w_view = first;
  for (int k = 0; k < n_visible; ++k, w_view = w_view == 0 ? n_walls - 1 : w_view - 1) {
    const WallView& v = views[w_view];
    const WallGeo& g = walls_[static_cast<std::size_t>(v.wall)];
    for (int i = g.first_panel + g.panel_count - 1; i >= g.first_panel; --i) {  // leftmost first
      const PanelGeo& q = panels_[static_cast<std::size_t>(i)];
      if (q.s_a_m >= v.s_hi) continue;
      if (q.s_b_m <= v.s_lo) break;
      const double s_right = std::max(q.s_a_m, v.s_lo);
      const double s_left = std::min(q.s_b_m, v.s_hi);
      const double z_r = v.z0 + s_right * v.dz;
      const double z_l = v.z0 + s_left * v.dz;
      if (z_r <= 1e-9 || z_l <= 1e-9) continue;  // only at the apex, which walls never reach
      const double inv_r = 1.0 / z_r;
      const double inv_l = 1.0 / z_l;
      const double lo = std::clamp(cx - cam.focal_px * (v.x0 + s_left * v.dx) * inv_l, 0.0, cam.width_px);
      const double hi = std::clamp(cx - cam.focal_px * (v.x0 + s_right * v.dx) * inv_r, 0.0, cam.width_px);
      if (hi - lo < 1.0) continue;
      const bool right_nearer = z_r <= z_l;
      const double s_near = right_nearer ? s_right : s_left;
      const double z = right_nearer ? z_r : z_l;
      const double x = v.x0 + s_near * v.dx;
      if (z * z + x * x > cam.range2_m2) continue;
      const double f_over_z = cam.focal_px * (right_nearer ? inv_r : inv_l);
      // Clipped to the image, rounded to whole pixels (values are >= 0, so +0.5 and truncate).
      const int top_px = static_cast<int>(std::clamp(cy - f_over_z * (q.top_m - cam.height_m), 0.0, cam.height_px) + 0.5);
      const int bottom_px = static_cast<int>(std::clamp(cy - f_over_z * (q.bottom_m - cam.height_m), 0.0, cam.height_px) + 0.5);
      if (bottom_px <= top_px) continue;
      emit(q, lo, hi, top_px, bottom_px, z);
    }
  }
}

int BlobFinder::blobs(const Pose& pose, int camera, Blob* out) const {
  int n = 0;
  scan(pose, std::cos(pose.heading_rad), std::sin(pose.heading_rad), cameras_[static_cast<std::size_t>(camera)],
       [&](const PanelGeo& q, double lo, double hi, int top, int bottom, double z) {
         out[n++] = {q.index, static_cast<Colour>(q.colour), lo, hi, top, bottom, z};
       });
  return n;
}

void BlobFinder::perceive(const Pose& pose, float* out) const {
  perceive(pose, std::cos(pose.heading_rad), std::sin(pose.heading_rad), out);
}

void BlobFinder::perceive(const Pose& pose, double ch, double sh, float* out) const {
  std::memset(out, 0, sizeof(float) * static_cast<std::size_t>(size_));
  for (std::size_t c = 0; c < cameras_.size(); ++c) {
    float* bins = out + static_cast<std::ptrdiff_t>(c) * bins_per_camera_;
    int used[kColourCount] = {0, 0, 0, 0};
    scan(pose, ch, sh, cameras_[c], [&](const PanelGeo& q, double, double, int top, int bottom, double) {
      const auto colour = static_cast<std::size_t>(q.colour);
      if (used[colour] < colour_bins_[colour]) {
        bins[colour_offset_[colour] + used[colour]++] = static_cast<float>(bottom - top);
      }
    });
  }
}

}  // namespace wmaze::world
