// The renderer: per-column ray casting into an undistorted canvas, one remap through the lens, then the sensor;
// all of it per region of the image, casting only the canvas columns a region reads.
#include "render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

namespace wmaze::world {

Lighting draw_lighting(const RenderParams& params, Rng& rng) {
  Lighting l;
  l.exposure = rng.uniform(params.exposure_min, params.exposure_max);
  l.colour_temperature_k = rng.uniform(params.colour_temperature_min_k, params.colour_temperature_max_k);
  return l;
}

struct Renderer::CameraData {
  Camera camera;
  LensModel lens;
  double focal_px = 0.0;
  double origin_x = 0.0;  // canvas pixel = focal * normalised + origin
  double origin_y = 0.0;
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;  // normalised extent of the canvas
  cv::Size canvas_size;
  cv::Mat map_xy;  // canvas -> image remap, fixed point
  cv::Mat map_float;  // the same in floats (CV_32FC2): which canvas pixels a region of the image reads
  cv::Mat map_frac;
  cv::Mat vignette;  // CV_32F gain per image pixel
  cv::Mat canvas;
  cv::Mat warped;   // the first `rows` image rows through the lens
  cv::Mat blurred;  // the same, blurred
  cv::Mat noise;  // CV_16SC3, a Gaussian field a little larger than the image, scaled by the noise sigma
  std::vector<int> canvas_rows_for;  // canvas rows needed to render the first r image rows
  std::vector<float> row_gain;

  struct Frame {  // the frame being drawn (start_frame)
    Vec2 p, fwd, right;
    int rows = 0;
    int canvas_rows = 0;
    std::array<float, 3> gain{};
    bool noisy = false;
    bool neutral = false;
    int dx = 0, dy = 0;
    float sign = 1.0f;
    cv::Mat out;                     // a header on the caller's image
    std::vector<int> cast_lo, cast_hi;  // per canvas column: the rows [lo, hi) cast this frame
    std::vector<cv::Rect> drawn;     // regions drawn this frame
  } frame;

  CameraData(const Camera& c, const Lens& l) : camera(c), lens(c, l) {}

  // The canvas must hold every ray the distorted image sees: undistort the image's outer border.
  void fit_canvas();
  // The canvas -> image remap (fixed point) and how many canvas rows the first r image rows read, made for
  // the first `rows` image rows when a frame first needs them (a robot that renders only the top rows never
  // pays for the rest: undistorting a pixel takes up to 50 iterations).
  void allocate_remap();
  void build_remap(int rows);
  int remap_rows = 0;
  // One Gaussian field per camera, drawn once from a fixed seed; each frame reads it at an offset and a sign drawn
  // from the caller's stream. Spatially white; successive frames see shifted copies, which the pipeline (one frame
  // at a time) cannot tell from fresh draws, at a fraction of the cost.
  void build_noise(double sigma, std::uint64_t seed);
  void build_vignette(double vignetting);
};

namespace {

constexpr int kCanvasMargin = 3;
constexpr int kNoiseMargin = 64;  // the noise field is this much larger than the image: 64 x 64 offsets

// The noisy sensor's row, 16 bytes at a time, with the scalar loop's operations in its order (bit-identical):
// returns how many bytes it did.
int sensor_row_simd(const std::uint8_t* in, const float* g, const std::int16_t* nz, float sign, std::uint8_t* o, int n) {
  const cv::v_float32x4 vsign = cv::v_setall_f32(sign);
  const cv::v_float32x4 half = cv::v_setall_f32(0.5f);
  const cv::v_float32x4 lo = cv::v_setzero_f32();
  const cv::v_float32x4 hi = cv::v_setall_f32(255.0f);
  int k = 0;
  for (; k + 16 <= n; k += 16) {
    cv::v_uint16x8 p0, p1;
    cv::v_expand(cv::v_load(in + k), p0, p1);
    cv::v_uint32x4 q[4];
    cv::v_expand(p0, q[0], q[1]);
    cv::v_expand(p1, q[2], q[3]);
    cv::v_int32x4 z[4];
    cv::v_expand(cv::v_load(nz + k), z[0], z[1]);
    cv::v_expand(cv::v_load(nz + k + 8), z[2], z[3]);
    cv::v_int32x4 out[4];
    for (int j = 0; j < 4; ++j) {
      const cv::v_float32x4 value = cv::v_cvt_f32(cv::v_reinterpret_as_s32(q[j])) * cv::v_load(g + k + 4 * j) + vsign * cv::v_cvt_f32(z[j]);
      out[j] = cv::v_trunc(cv::v_min(cv::v_max(value + half, lo), hi));
    }
    cv::v_store(o + k, cv::v_pack_u(cv::v_pack(out[0], out[1]), cv::v_pack(out[2], out[3])));
  }
  return k;
}

std::array<float, 3> bgr(const Rgb& c) {
  return {static_cast<float>(c.b), static_cast<float>(c.g), static_cast<float>(c.r)};
}

// One canvas column as segments top to bottom: boundaries[0] = -inf < ... < boundaries[n] = +inf.
struct Column {
  static constexpr int kMax = 10;
  std::array<double, kMax + 1> boundary{};
  std::array<std::array<float, 3>, kMax> colour{};
  int n = 0;
  void start(const std::array<float, 3>& c) {
    boundary[0] = -std::numeric_limits<double>::infinity();
    colour[0] = c;
    n = 1;
  }
  void then(double at_row, const std::array<float, 3>& c) {  // a new segment from at_row down
    at_row = std::max(at_row, boundary[static_cast<std::size_t>(n - 1)]);
    boundary[static_cast<std::size_t>(n)] = at_row;
    colour[static_cast<std::size_t>(n)] = c;
    ++n;
  }
  // Writes rows [row_lo, row_hi) of the column into the canvas with exact coverage at the boundary pixels; a
  // pixel's value depends only on the segments, not on which rows are written. The canvas is stored transposed
  // (one canvas column per Mat row), so a column is contiguous.
  void write(cv::Mat& canvas_t, int col, int rows, int row_lo, int row_hi) const {
    std::uint8_t* base = canvas_t.ptr<std::uint8_t>(col);
    auto put = [&](int r, const std::array<float, 3>& c) {
      std::uint8_t* px = base + 3 * r;
      px[0] = static_cast<std::uint8_t>(c[0] + 0.5f);
      px[1] = static_cast<std::uint8_t>(c[1] + 0.5f);
      px[2] = static_cast<std::uint8_t>(c[2] + 0.5f);
    };
    for (int j = 0; j < n; ++j) {
      const double lo = std::max(bounds(j), -0.5);
      const double hi = std::min(bounds(j + 1), rows - 0.5);
      if (!(hi > lo)) continue;
      const int r0 = std::max(static_cast<int>(std::ceil(lo + 0.5)), row_lo);
      const int r1 = std::min(static_cast<int>(std::floor(hi - 0.5)), row_hi - 1);
      for (int r = r0; r <= r1; ++r) put(r, colour[static_cast<std::size_t>(j)]);
    }
    for (int j = 1; j < n; ++j) {
      const double b = bounds(j);
      if (!(b > -0.5 && b < rows - 0.5)) continue;
      const int r = static_cast<int>(std::floor(b + 0.5));
      if (r < row_lo || r >= row_hi) continue;
      const double top = r - 0.5;
      const double bottom = r + 0.5;
      std::array<float, 3> mix{0.0f, 0.0f, 0.0f};
      for (int k = 0; k < n; ++k) {
        const double w = std::min(bottom, bounds(k + 1)) - std::max(top, bounds(k));
        if (w <= 0.0) continue;
        for (std::size_t ch = 0; ch < 3; ++ch) mix[ch] += static_cast<float>(w) * colour[static_cast<std::size_t>(k)][ch];
      }
      put(r, mix);
    }
  }

 private:
  [[nodiscard]] double bounds(int j) const {
    return j >= n ? std::numeric_limits<double>::infinity() : boundary[static_cast<std::size_t>(j)];
  }
};

}  // namespace

void Renderer::CameraData::fit_canvas() {
  const cv::Size size = lens.image_size();
  std::vector<cv::Point2d> border;
  const double w = size.width;
  const double h = size.height;
  for (double u = -0.5; u <= w - 0.5; u += 1.0) {
    border.push_back({u, -0.5});
    border.push_back({u, h - 0.5});
  }
  for (double v = -0.5; v <= h - 0.5; v += 1.0) {
    border.push_back({-0.5, v});
    border.push_back({w - 0.5, v});
  }
  const std::vector<cv::Point2d> rays = lens.undistort(border);
  x_min = x_max = rays.front().x;
  y_min = y_max = rays.front().y;
  for (const cv::Point2d& r : rays) {
    x_min = std::min(x_min, r.x);
    x_max = std::max(x_max, r.x);
    y_min = std::min(y_min, r.y);
    y_max = std::max(y_max, r.y);
  }
  focal_px = lens.camera_matrix()(0, 0);
  const double f = focal_px;
  origin_x = -f * x_min + kCanvasMargin;
  origin_y = -f * y_min + kCanvasMargin;
  canvas_size = cv::Size(static_cast<int>(std::ceil(f * (x_max - x_min))) + 2 * kCanvasMargin + 1,
                         static_cast<int>(std::ceil(f * (y_max - y_min))) + 2 * kCanvasMargin + 1);
  x_min = -origin_x / f;
  x_max = (canvas_size.width - 1 - origin_x) / f;
  y_min = -origin_y / f;
  y_max = (canvas_size.height - 1 - origin_y) / f;
}

void Renderer::CameraData::allocate_remap() {
  const cv::Size size = lens.image_size();
  map_float.create(size, CV_32FC2);
  map_xy.create(size, CV_16SC2);
  map_frac.create(size, CV_16UC1);
  canvas_rows_for.assign(static_cast<std::size_t>(size.height) + 1, 0);
  remap_rows = 0;
}

void Renderer::CameraData::build_remap(int rows) {
  if (rows <= remap_rows) return;
  const cv::Size size = lens.image_size();
  const double f = focal_px;
  std::vector<cv::Point2d> pixels;
  pixels.reserve(static_cast<std::size_t>((rows - remap_rows) * size.width));
  for (int v = remap_rows; v < rows; ++v) {
    for (int u = 0; u < size.width; ++u) pixels.push_back({static_cast<double>(u), static_cast<double>(v)});
  }
  const std::vector<cv::Point2d> normalised = lens.undistort(pixels);  // point by point: the same in any batch
  for (int v = remap_rows; v < rows; ++v) {
    auto* row = map_float.ptr<cv::Vec2f>(v);
    for (int u = 0; u < size.width; ++u) {
      const cv::Point2d& n = normalised[static_cast<std::size_t>((v - remap_rows) * size.width + u)];
      // Swapped: the canvas is stored transposed.
      row[u] = cv::Vec2f(static_cast<float>(f * n.y + origin_y), static_cast<float>(f * n.x + origin_x));
    }
  }
  cv::Mat xy = map_xy.rowRange(remap_rows, rows);
  cv::Mat frac = map_frac.rowRange(remap_rows, rows);
  cv::convertMaps(map_float.rowRange(remap_rows, rows), cv::noArray(), xy, frac, CV_16SC2);
  int need = canvas_rows_for[static_cast<std::size_t>(remap_rows)];
  for (int v = remap_rows; v < rows; ++v) {
    const auto* row = map_float.ptr<cv::Vec2f>(v);
    for (int u = 0; u < size.width; ++u) need = std::max(need, static_cast<int>(std::ceil(row[u][0])) + 2);
    canvas_rows_for[static_cast<std::size_t>(v) + 1] = std::min(need, canvas_size.height);
  }
  remap_rows = rows;
}

void Renderer::CameraData::build_noise(double sigma, std::uint64_t seed) {
  const cv::Size size = lens.image_size();
  cv::Mat field(size.height + kNoiseMargin, size.width + kNoiseMargin, CV_32FC3);
  cv::RNG fixed(seed);
  fixed.fill(field, cv::RNG::NORMAL, 0.0, sigma);
  field.convertTo(noise, CV_16SC3);
}

void Renderer::CameraData::build_vignette(double vignetting) {
  const cv::Size size = lens.image_size();
  const cv::Matx33d& k = lens.camera_matrix();
  const double w = size.width;
  const double h = size.height;
  vignette.create(size, CV_32F);
  const double rmax2 = (0.5 * w) * (0.5 * w) + (0.5 * h) * (0.5 * h);
  for (int v = 0; v < size.height; ++v) {
    auto* row = vignette.ptr<float>(v);
    for (int u = 0; u < size.width; ++u) {
      const double du = u - k(0, 2);
      const double dv = v - k(1, 2);
      row[u] = static_cast<float>(1.0 - vignetting * (du * du + dv * dv) / rmax2);
    }
  }
}

Renderer::Renderer(const Scenario& scenario) : scenario_(scenario), params_(scenario.render), finder_(scenario_) {
  for (std::size_t w = 0; w < scenario_.walls.size(); ++w) {
    const Wall& wall = scenario_.walls[w];
    WallPanels wp;
    const Vec2 d = wall.to - wall.from;
    wp.unit = (1.0 / norm(d)) * d;
    for (std::size_t i = 0; i < scenario_.panels.size(); ++i) {
      const Panel& pn = scenario_.panels[i];
      if (pn.wall != static_cast<int>(w)) continue;
      wp.panels.push_back({dot(wp.unit, pn.end_a - wall.from), dot(wp.unit, pn.end_b - wall.from), static_cast<int>(i)});
    }
    walls_.push_back(wp);
  }
  for (std::size_t c = 0; c < scenario_.cameras.size(); ++c) {
    auto cam = std::make_unique<CameraData>(scenario_.cameras[c], params_.lens);
    const LensModel& lens = cam->lens;
    const cv::Size size = lens.image_size();
    const cv::Matx33d& k = lens.camera_matrix();
    const double corner_r = std::hypot((size.width * 0.5 + 1.0) / k(0, 0), (size.height * 0.5 + 1.0) / k(1, 1));
    if (lens.monotonic_radius() <= corner_r) {
      throw ScenarioError(scenario_.source + ": render.lens: the distortion model folds over inside the image of camera " +
                          std::to_string(c) + "; reduce the coefficients");
    }
    cam->fit_canvas();
    cam->allocate_remap();
    if (params_.noise_sigma > 0.0) cam->build_noise(params_.noise_sigma, 0x5EED0000ULL + c);
    cam->build_vignette(params_.vignetting);
    cam->canvas.create(cam->canvas_size.width, cam->canvas_size.height, CV_8UC3);  // transposed
    cameras_.push_back(std::move(cam));
  }
}

Renderer::~Renderer() = default;

const LensModel& Renderer::lens(int camera) const { return cameras_.at(static_cast<std::size_t>(camera))->lens; }

namespace {

// The wall a ray from p along d (forward component 1) meets first: its index (-1: none), its depth in z (left
// as it was when none is nearer).
int first_wall(const std::vector<Wall>& walls, const Vec2& p, const Vec2& d, double& z) {
  int hit = -1;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    const double denom = dot(wall.inward_normal, d);
    if (denom >= -1e-12) continue;
    const double t = (dot(wall.inward_normal, p) - wall.offset_m) / -denom;
    if (t < z) {
      z = t;
      hit = static_cast<int>(w);
    }
  }
  return hit;
}

// The platform's patch in a column: the depths where its floor line is inside the disc (centre at -to_centre
// from the camera), cut at the wall's depth; false where it has none.
bool platform_depths(const Vec2& to_centre, double radius, const Vec2& d, double z_wall, double& z_near, double& z_far) {
  const double a = dot(d, d);
  const double b = 2.0 * dot(to_centre, d);
  const double c = dot(to_centre, to_centre) - radius * radius;
  const double disc = b * b - 4.0 * a * c;
  if (!(disc > 0.0)) return false;
  const double sq = std::sqrt(disc);
  z_far = std::min((-b + sq) / (2.0 * a), z_wall);
  z_near = (-b - sq) / (2.0 * a);
  return z_far > 0.0 && z_far > z_near;
}

}  // namespace

void Renderer::render_columns(CameraData& cam, int col_lo, int col_hi, int row_lo, int row_hi) {
  if (row_hi <= row_lo) return;
  const Vec2 fwd = cam.frame.fwd;
  const Vec2 right = cam.frame.right;
  const Vec2 p = cam.frame.p;
  const int canvas_rows = cam.frame.canvas_rows;
  const double f = cam.focal_px;
  const double cam_h = cam.camera.height_m;
  const auto background = bgr(params_.background_rgb);
  const auto wall_colour = bgr(params_.wall_rgb);
  const auto floor_colour = bgr(params_.floor_rgb);
  const auto strip_colour = bgr(params_.strip_rgb);
  const auto patch_colour = bgr(params_.platform_rgb);
  std::array<std::array<float, 3>, kColourCount> panel_colour{};
  for (std::size_t i = 0; i < panel_colour.size(); ++i) panel_colour[i] = bgr(params_.panel_rgb[i]);
  const Vec2 to_centre = p - scenario_.platform.centre;
  const double radius = scenario_.platform.radius_m;

  auto row_of = [&](double height_m, double z) { return f * (cam_h - height_m) / z + cam.origin_y; };
  Column col;
  for (int i = col_lo; i < col_hi; ++i) {
    int& cast_lo = cam.frame.cast_lo[static_cast<std::size_t>(i)];
    int& cast_hi = cam.frame.cast_hi[static_cast<std::size_t>(i)];
    if (cast_hi > cast_lo && cast_lo <= row_lo && cast_hi >= row_hi) continue;  // cast already
    const double xn = (i - cam.origin_x) / f;
    const Vec2 d = fwd + xn * right;  // forward component 1: the ray parameter is the depth
    double z = std::numeric_limits<double>::infinity();
    const int hit = first_wall(scenario_.walls, p, d, z);
    col.start(background);
    if (hit >= 0 && z > 1e-6) {
      const Wall& wall = scenario_.walls[static_cast<std::size_t>(hit)];
      const Vec2 q = p + z * d;
      const WallPanels& wp = walls_[static_cast<std::size_t>(hit)];
      const double s = dot(wp.unit, q - wall.from);
      const Panel* panel = nullptr;
      for (const PanelOnWall& pw : wp.panels) {
        if (s >= pw.s_a && s < pw.s_b) {
          panel = &scenario_.panels[static_cast<std::size_t>(pw.index)];
          break;
        }
      }
      col.then(row_of(params_.wall_height_m, z), wall_colour);
      if (panel != nullptr) {
        const bool strip = panel->colour == Colour::kGreen || panel->colour == Colour::kYellow;
        if (strip && params_.strip_height_m > 0.0) {
          col.then(row_of(panel->top_m + params_.strip_height_m, z), strip_colour);
        }
        col.then(row_of(panel->top_m, z), panel_colour[static_cast<std::size_t>(panel->colour)]);
        col.then(row_of(panel->bottom_m, z), wall_colour);
      }
      col.then(row_of(0.0, z), floor_colour);
      double z_near = 0.0;
      double z_far = 0.0;
      if (platform_depths(to_centre, radius, d, z, z_near, z_far)) {
        col.then(row_of(0.0, z_far), patch_colour);
        if (z_near > 0.0) col.then(row_of(0.0, z_near), floor_colour);
      }
    }
    if (cast_hi <= cast_lo) {
      col.write(cam.canvas, i, canvas_rows, row_lo, row_hi);
      cast_lo = row_lo;
      cast_hi = row_hi;
    } else {  // the rows missing above and below what is cast (its hull: a gap between is cast too)
      if (row_lo < cast_lo) col.write(cam.canvas, i, canvas_rows, row_lo, cast_lo);
      if (row_hi > cast_hi) col.write(cam.canvas, i, canvas_rows, cast_hi, row_hi);
      cast_lo = std::min(cast_lo, row_lo);
      cast_hi = std::max(cast_hi, row_hi);
    }
  }
}

void Renderer::render(const Pose& pose, int camera, const Lighting& lighting, Rng& noise, cv::Mat& out, int rows) {
  start_frame(pose, camera, lighting, noise, out, rows);
  const CameraData& cam = *cameras_.at(static_cast<std::size_t>(camera));
  draw_region(camera, cv::Rect(0, 0, out.cols, cam.frame.rows));
  if (cam.frame.rows < out.rows) out.rowRange(cam.frame.rows, out.rows).setTo(cv::Scalar(0, 0, 0));
}

const std::vector<cv::Rect>& Renderer::drawn(int camera) const { return cameras_.at(static_cast<std::size_t>(camera))->frame.drawn; }

void Renderer::start_frame(const Pose& pose, int camera, const Lighting& lighting, Rng& noise, cv::Mat& out, int rows) {
  CameraData& cam = *cameras_.at(static_cast<std::size_t>(camera));
  CameraData::Frame& fr = cam.frame;
  const cv::Size size = cam.lens.image_size();
  fr.rows = rows <= 0 ? size.height : std::min(rows, size.height);
  cam.build_remap(fr.rows);
  fr.canvas_rows = cam.canvas_rows_for[static_cast<std::size_t>(fr.rows)];
  const double heading = pose.heading_rad + cam.camera.heading_rad;
  fr.fwd = {std::cos(heading), std::sin(heading)};
  fr.right = {fr.fwd.y, -fr.fwd.x};
  fr.p = {pose.x_m, pose.y_m};
  // A simple tint for an imperfect white balance: warmer light, more red and less blue, relative to 6500 K.
  const double t = lighting.colour_temperature_k;
  fr.gain = {static_cast<float>(lighting.exposure * std::pow(t / 6500.0, 0.45)), static_cast<float>(lighting.exposure),
             static_cast<float>(lighting.exposure * std::pow(6500.0 / t, 0.35))};
  fr.noisy = params_.noise_sigma > 0.0;
  fr.neutral = fr.gain[0] == 1.0f && fr.gain[1] == 1.0f && fr.gain[2] == 1.0f && params_.vignetting == 0.0;
  fr.dx = fr.dy = 0;
  fr.sign = 1.0f;
  if (fr.noisy) {
    fr.dx = noise.below(kNoiseMargin);
    fr.dy = noise.below(kNoiseMargin);
    fr.sign = noise.uniform() < 0.5 ? -1.0f : 1.0f;
  }
  out.create(size, CV_8UC3);
  fr.out = out;
  fr.drawn.clear();
  fr.cast_lo.assign(static_cast<std::size_t>(cam.canvas_size.width), 0);
  fr.cast_hi.assign(static_cast<std::size_t>(cam.canvas_size.width), 0);
  cam.warped.create(fr.rows, size.width, CV_8UC3);
  if (params_.blur_sigma_px > 0.0) cam.blurred.create(fr.rows, size.width, CV_8UC3);
}

void Renderer::draw_region(int camera, const cv::Rect& region) {
  CameraData& cam = *cameras_.at(static_cast<std::size_t>(camera));
  CameraData::Frame& fr = cam.frame;
  const cv::Size size = cam.lens.image_size();
  const cv::Rect image(0, 0, size.width, fr.rows);
  const cv::Rect r = region & image;
  if (r.empty()) return;
  // The blur reads this far: the pixels of r are exact when the lens image is exact on r grown by it.
  const bool blur = params_.blur_sigma_px > 0.0;
  const int reach = blur ? (cvRound(params_.blur_sigma_px * 3 * 2 + 1) | 1) / 2 : 0;
  const cv::Rect grown = cv::Rect(r.x - reach, r.y - reach, r.width + 2 * reach, r.height + 2 * reach) & image;
  // The canvas pixels the remap reads for it (bilinear: floor and floor + 1; a pixel more each side), cast
  // where this frame has not cast them yet. The canvas is transposed: a map's x is a canvas row.
  float x_lo = std::numeric_limits<float>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (int v = grown.y; v < grown.y + grown.height; ++v) {
    const auto* m = cam.map_float.ptr<cv::Vec2f>(v);
    for (int u = grown.x; u < grown.x + grown.width; ++u) {
      x_lo = std::min(x_lo, m[u][0]);
      x_hi = std::max(x_hi, m[u][0]);
      y_lo = std::min(y_lo, m[u][1]);
      y_hi = std::max(y_hi, m[u][1]);
    }
  }
  const int c0 = std::clamp(static_cast<int>(std::floor(y_lo)) - 1, 0, cam.canvas_size.width);
  const int c1 = std::clamp(static_cast<int>(std::floor(y_hi)) + 3, c0, cam.canvas_size.width);
  const int q0 = std::clamp(static_cast<int>(std::floor(x_lo)) - 1, 0, fr.canvas_rows);
  const int q1 = std::clamp(static_cast<int>(std::floor(x_hi)) + 3, q0, fr.canvas_rows);
  render_columns(cam, c0, c1, q0, q1);
  const auto bg = params_.background_rgb;
  cv::Mat warped = cam.warped(grown);
  cv::remap(cam.canvas, warped, cam.map_xy(grown), cam.map_frac(grown), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar(bg.b, bg.g, bg.r));
  const cv::Mat* sensor = &cam.warped;
  if (blur) {
    // Isolated: the region's own edge is reflected, which only the outer `reach` pixels of `grown` see (not
    // kept); and OpenCV blurs an 8-bit image in its bit-exact fixed point only when it reads nothing outside
    // it (a submatrix otherwise goes through floats, 1-2 levels off), so every region matches the whole image.
    cv::Mat blurred = cam.blurred(grown);
    cv::GaussianBlur(warped, blurred, cv::Size(0, 0), params_.blur_sigma_px, 0.0, cv::BORDER_REFLECT_101 | cv::BORDER_ISOLATED);
    sensor = &cam.blurred;
  }
  fr.drawn.push_back(r);
  cv::Mat out = fr.out;
  if (fr.neutral && !fr.noisy) {
    (*sensor)(r).copyTo(out(r));
    return;
  }
  const int n = 3 * r.width;
  cam.row_gain.resize(static_cast<std::size_t>(n));
  for (int v = r.y; v < r.y + r.height; ++v) {
    const auto* in = sensor->ptr<std::uint8_t>(v) + 3 * r.x;
    const auto* vig = cam.vignette.ptr<float>(v) + r.x;
    auto* o = out.ptr<std::uint8_t>(v) + 3 * r.x;
    float* g = cam.row_gain.data();
    for (int u = 0; u < r.width; ++u) {
      g[3 * u] = fr.gain[0] * vig[u];
      g[3 * u + 1] = fr.gain[1] * vig[u];
      g[3 * u + 2] = fr.gain[2] * vig[u];
    }
    if (fr.noisy) {
      const std::int16_t* nz = cam.noise.ptr<std::int16_t>(v + fr.dy) + 3 * (fr.dx + r.x);
      const float sign = fr.sign;
      const int done = sensor_row_simd(in, g, nz, sign, o, n);
      for (int k = done; k < n; ++k) {
        const float value = static_cast<float>(in[k]) * g[k] + sign * static_cast<float>(nz[k]);
        o[k] = static_cast<std::uint8_t>(std::clamp(value + 0.5f, 0.0f, 255.0f));
      }
    } else {
      for (int k = 0; k < n; ++k) o[k] = static_cast<std::uint8_t>(std::clamp(static_cast<float>(in[k]) * g[k] + 0.5f, 0.0f, 255.0f));
    }
  }
}

std::vector<PanelTruth> Renderer::truth(const Pose& pose, int camera) const {
  const CameraData& cam = *cameras_.at(static_cast<std::size_t>(camera));
  const double heading = pose.heading_rad + cam.camera.heading_rad;
  const Vec2 fwd{std::cos(heading), std::sin(heading)};
  const Vec2 left{-fwd.y, fwd.x};
  const Vec2 p{pose.x_m, pose.y_m};
  const double w = cam.lens.image_size().width;
  const double h = cam.lens.image_size().height;
  std::array<Blob, kMaxPanels> blobs{};
  const int n_blobs = finder_.blobs(pose, camera, blobs.data());

  std::vector<PanelTruth> out;
  for (std::size_t i = 0; i < scenario_.panels.size(); ++i) {
    const Panel& panel = scenario_.panels[i];
    // The panel's outline in camera coordinates (x right, y down, z forward), walked edge by edge.
    auto cam_point = [&](Vec2 q, double height_m) {
      const Vec2 r = q - p;
      return cv::Point3d(-dot(left, r), cam.camera.height_m - height_m, dot(fwd, r));
    };
    const std::array<cv::Point3d, 4> corners{cam_point(panel.end_a, panel.bottom_m), cam_point(panel.end_b, panel.bottom_m),
                                             cam_point(panel.end_b, panel.top_m), cam_point(panel.end_a, panel.top_m)};
    double lo_u = std::numeric_limits<double>::infinity(), hi_u = -lo_u, lo_v = lo_u, hi_v = -lo_u;
    bool beyond_left = false, beyond_right = false, beyond_top = false, beyond_bottom = false, inside = false;
    constexpr int kSamples = 400;
    for (int e = 0; e < 4; ++e) {
      const cv::Point3d a = corners[static_cast<std::size_t>(e)];
      const cv::Point3d b = corners[static_cast<std::size_t>((e + 1) % 4)];
      for (int s = 0; s <= kSamples; ++s) {
        const double t = static_cast<double>(s) / kSamples;
        const cv::Point3d q = a + t * (b - a);
        if (q.z <= 1e-6) {  // behind the camera: the outline leaves the image sideways
          (q.x < 0.0 ? beyond_left : beyond_right) = true;
          continue;
        }
        const double xn = q.x / q.z;
        const double yn = q.y / q.z;
        if (xn < cam.x_min || xn > cam.x_max || yn < cam.y_min || yn > cam.y_max) {
          if (xn < cam.x_min) beyond_left = true;
          if (xn > cam.x_max) beyond_right = true;
          if (yn < cam.y_min) beyond_top = true;
          if (yn > cam.y_max) beyond_bottom = true;
          continue;
        }
        const cv::Point2d px = cam.lens.distort({xn, yn});
        const double u = px.x + 0.5;  // OpenCV pixel centres -> pixel edges
        const double v = px.y + 0.5;
        if (u < 0.0) beyond_left = true;
        if (u > w) beyond_right = true;
        if (v < 0.0) beyond_top = true;
        if (v > h) beyond_bottom = true;
        if (u < 0.0 || u > w || v < 0.0 || v > h) continue;
        inside = true;
        lo_u = std::min(lo_u, u);
        hi_u = std::max(hi_u, u);
        lo_v = std::min(lo_v, v);
        hi_v = std::max(hi_v, v);
      }
    }
    if (!inside) continue;
    PanelTruth t;
    t.panel = static_cast<int>(i);
    t.colour = panel.colour;
    t.left_px = beyond_left ? 0.0 : lo_u;
    t.right_px = beyond_right ? w : hi_u;
    t.top_px = beyond_top ? 0.0 : lo_v;
    t.bottom_px = beyond_bottom ? h : hi_v;
    for (int b = 0; b < n_blobs; ++b) {
      if (blobs[static_cast<std::size_t>(b)].panel != t.panel) continue;
      t.in_pinhole = true;
      t.pinhole = blobs[static_cast<std::size_t>(b)];
      t.fully_visible = t.pinhole.left_px > 0.0 && t.pinhole.right_px < w && t.pinhole.top_px > 0;
    }
    out.push_back(t);
  }
  std::sort(out.begin(), out.end(),
            [](const PanelTruth& a, const PanelTruth& b) { return a.left_px + a.right_px < b.left_px + b.right_px; });
  return out;
}

}  // namespace wmaze::world
