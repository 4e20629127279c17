// The panel pipeline: remap, median passes and HSV + RGB labels on the horizon rows, sides from them; then remap
// and median passes on each end of each panel, top edges by scanning up with the mean colour of that end.
#include "panel_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "median3.hpp"

namespace wmaze::vision {

namespace {
constexpr int kMinRegionWidth = 8;  // px: 24 bytes a row, so the median runs 16 bytes at a time
constexpr int kChunkRows = 64;      // a strip is filtered this many rows at a time, bottom up, as far as its scan reads
constexpr int kOneStripPx = 64;     // a panel at most this wide has one strip for both its ends (fewer, larger regions)
}  // namespace

PanelPipeline::PanelPipeline(const VisionConfig& config, const CameraCalibration& calibration)
    : config_(config), calibration_(calibration), size_(calibration.image_size) {
  new_k_ = calibration.camera_matrix;
  new_k_(0, 1) = 0.0;
  new_k_(0, 2) = 0.5 * (size_.width - 1);
  new_k_(1, 2) = 0.5 * (size_.height - 1);
  horizon_ = size_.height / 2;
  for (std::size_t c = 0; c < rules_.size(); ++c) rules_[c] = PixelRule(config.rules[c]);
  cv::Mat map1, map2;
  cv::initUndistortRectifyMap(calibration.camera_matrix, calibration.distortion, cv::noArray(), new_k_, size_, CV_16SC2,
                              map1, map2);
  map_full_xy_ = map1;
  map_full_frac_ = map2;
  cv::Mat map_float;
  cv::initUndistortRectifyMap(calibration.camera_matrix, calibration.distortion, cv::noArray(), new_k_,
                              cv::Size(size_.width, horizon_), CV_32FC2, map_float, cv::noArray());
  double lo = 0.0, hi = 0.0;
  std::vector<cv::Mat> xy;
  cv::split(map_float, xy);
  cv::minMaxLoc(xy[1], &lo, &hi);
  source_rows_ = std::clamp(static_cast<int>(std::ceil(hi)) + 2, 1, size_.height);
  map_top_xy_ = map1.rowRange(0, horizon_).clone();
  map_top_frac_ = map2.rowRange(0, horizon_).clone();
  map_top_float_ = map_float;
  const cv::Size top_size(size_.width, horizon_);
  for (cv::Mat* m : {&top_, &filtered_, &scratch_a_, &scratch_b_}) m->create(top_size, CV_8UC3);
  labels_.create(top_size, CV_8U);
  column_label_.assign(static_cast<std::size_t>(size_.width), 0);
}

PanelPipeline::Region PanelPipeline::region(const cv::Rect& top) const {
  const int m = config_.median_passes * (config_.median_ksize / 2);
  Region r;
  r.top = (top + cv::Size(2 * m, 2 * m) - cv::Point(m, m)) & cv::Rect(0, 0, size_.width, horizon_);
  // The frame pixels the remap reads for it: bilinear reads floor and floor + 1; a pixel more each side.
  float x_lo = std::numeric_limits<float>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (int v = r.top.y; v < r.top.y + r.top.height; ++v) {
    const auto* map = map_top_float_.ptr<cv::Vec2f>(v);
    for (int u = r.top.x; u < r.top.x + r.top.width; ++u) {
      x_lo = std::min(x_lo, map[u][0]);
      x_hi = std::max(x_hi, map[u][0]);
      y_lo = std::min(y_lo, map[u][1]);
      y_hi = std::max(y_hi, map[u][1]);
    }
  }
  if (r.top.empty()) return r;
  const int c0 = std::clamp(static_cast<int>(std::floor(x_lo)) - 1, 0, size_.width - 1);
  const int c1 = std::clamp(static_cast<int>(std::floor(x_hi)) + 3, c0 + 1, size_.width);
  const int r0 = std::clamp(static_cast<int>(std::floor(y_lo)) - 1, 0, size_.height - 1);
  const int r1 = std::clamp(static_cast<int>(std::floor(y_hi)) + 3, r0 + 1, size_.height);
  r.source = cv::Rect(c0, r0, c1 - c0, r1 - r0);
  return r;
}

// Exact inside `inner` (the region without its margin): a median at a pixel reads only pixels within
// ksize / 2 of it, so after p passes the pixels within p * (ksize / 2) of the margin's edge are the only
// ones that differ from filtering the whole top half; the image's own edges are edges of both.
void PanelPipeline::filter_region(const cv::Mat& bgr, const Region& r) {
  const cv::Rect& d = r.top;
  cv::Mat top = top_(d);
  cv::remap(bgr, top, map_top_xy_(d), map_top_frac_(d), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  const int passes = config_.median_passes;
  if (passes == 0) {
    top.copyTo(filtered_(d));
    return;
  }
  cv::Mat src = top;
  for (int i = 0; i < passes; ++i) {
    cv::Mat dst = (i % 2 == 0 ? scratch_a_ : scratch_b_)(d);
    if (config_.median_ksize == 3) {
      median3x3(src, dst, padded_);
    } else {
      cv::medianBlur(src, dst, config_.median_ksize);
    }
    src = dst;
  }
  const int m = passes * (config_.median_ksize / 2);
  // Only the exact part: the margin of another region must not overwrite pixels already filtered.
  const cv::Rect whole(0, 0, size_.width, horizon_);
  const int x0 = d.x == 0 ? 0 : d.x + m;
  const int y0 = d.y == 0 ? 0 : d.y + m;
  const int x1 = d.x + d.width == whole.width ? whole.width : d.x + d.width - m;
  const int y1 = d.y + d.height == whole.height ? whole.height : d.y + d.height - m;
  if (x1 <= x0 || y1 <= y0) return;
  const cv::Rect inner(x0, y0, x1 - x0, y1 - y0);
  src(inner - d.tl()).copyTo(filtered_(inner));
}

cv::Mat PanelPipeline::top_half_labels(const cv::Mat& bgr) const {
  cv::Mat top, filtered, scratch, hsv, labels;
  cv::remap(bgr, top, map_top_xy_, map_top_frac_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  top.copyTo(filtered);
  for (int i = 0; i < config_.median_passes; ++i) {
    cv::medianBlur(filtered, scratch, config_.median_ksize);
    std::swap(filtered, scratch);
  }
  labels.create(filtered.size(), CV_8U);
  label_rows(filtered, hsv, labels, 0, filtered.rows);
  return labels;
}

cv::Mat PanelPipeline::undistort_full(const cv::Mat& bgr) const {
  cv::Mat out;
  cv::remap(bgr, out, map_full_xy_, map_full_frac_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

void PanelPipeline::label_rows(const cv::Mat& filtered, cv::Mat& hsv, cv::Mat& labels, int row_lo, int row_hi) const {
  const cv::Mat rows = filtered.rowRange(row_lo, row_hi);
  cv::cvtColor(rows, hsv, cv::COLOR_BGR2HSV);
  for (int v = row_lo; v < row_hi; ++v) {
    const auto* bgr = filtered.ptr<std::uint8_t>(v);
    const auto* h = hsv.ptr<std::uint8_t>(v - row_lo);
    auto* lab = labels.ptr<std::uint8_t>(v);
    for (int u = 0; u < filtered.cols; ++u) {
      const int k = 3 * u;
      std::uint8_t l = 0;
      for (int c = 0; c < kPanelColours; ++c) {
        if (rules_[static_cast<std::size_t>(c)].holds(h[k], h[k + 1], h[k + 2], bgr[k], bgr[k + 1], bgr[k + 2])) {
          l = static_cast<std::uint8_t>(c + 1);
          break;
        }
      }
      lab[u] = l;
    }
  }
}

void PanelPipeline::find_sides() {
  const int rows = std::min(config_.side_rows, labels_.rows);
  const int first = labels_.rows - rows;
  std::array<int, kPanelColours + 1> votes{};
  for (int u = 0; u < labels_.cols; ++u) {
    votes.fill(0);
    for (int v = first; v < labels_.rows; ++v) ++votes[labels_.at<std::uint8_t>(v, u)];
    int best = 0;
    for (int c = 1; c <= kPanelColours; ++c) {
      if (2 * votes[static_cast<std::size_t>(c)] > rows) best = c;
    }
    column_label_[static_cast<std::size_t>(u)] = best;
  }
  // Runs of one colour, bridging short colourless gaps.
  panels_.clear();
  const int w = labels_.cols;
  int u = 0;
  while (u < w) {
    const int c = column_label_[static_cast<std::size_t>(u)];
    if (c == 0) {
      ++u;
      continue;
    }
    int end = u + 1;  // one past the last column of colour c
    int probe = end;
    while (probe < w) {
      const int l = column_label_[static_cast<std::size_t>(probe)];
      if (l == c) {
        end = ++probe;
      } else if (l == 0 && probe - end < config_.max_gap_px) {
        ++probe;
      } else {
        break;
      }
    }
    if (end - u >= config_.min_width_px) {
      PanelDetection d;
      d.colour = static_cast<PanelColour>(c - 1);
      d.left_px = u;
      d.right_px = end;
      panels_.push_back(d);
    }
    u = end;
  }
}

cv::Vec3d PanelPipeline::row_mean(int row, int col_lo, int col_hi) const {
  const auto* px = filtered_.ptr<std::uint8_t>(row);
  int b = 0, g = 0, r = 0;
  for (int u = col_lo; u < col_hi; ++u) {
    b += px[3 * u];
    g += px[3 * u + 1];
    r += px[3 * u + 2];
  }
  const double n = col_hi - col_lo;
  return {b / n, g / n, r / n};
}

void PanelPipeline::filter_rows(Scan& scan, int row) {
  Strip& s = scan.strip;
  while (row < s.filtered_from && s.filtered_from > 0) {  // the next chunk up
    const int from = std::max(0, s.filtered_from - kChunkRows);
    const Region r = region(cv::Rect(s.cols.x, from, s.cols.width, s.filtered_from - from));
    scan.regions.need(r.source);
    filter_region(scan.bgr, r);
    s.filtered_from = from;
  }
}

double PanelPipeline::scan_top(int col_lo, int col_hi, const PixelRule& rule, Scan& scan) {
  // Up from the bottom row of the top half while the mean colour of the strip still satisfies the rule.
  int top = filtered_.rows;
  for (int v = filtered_.rows - 1; v >= 0; --v) {
    filter_rows(scan, v);
    const cv::Vec3d m = row_mean(v, col_lo, col_hi);
    if (!rule.holds_mean(m[0], m[1], m[2])) break;
    top = v;
  }
  if (top >= filtered_.rows) return filtered_.rows;
  if (top < 3) return top;  // reaches the top of the image: clipped there
  // Sub-pixel edge: each row near the edge is a mix of the panel's colour (below) and what is above it
  // (a black strip or the wall); the panel's share of rows top-2..top+1 adds up to its length in them.
  filter_rows(scan, top - 3);
  const cv::Vec3d above = row_mean(top - 3, col_lo, col_hi);
  cv::Vec3d panel(0.0, 0.0, 0.0);
  int n = 0;
  for (int v = top + 2; v <= top + 4 && v < filtered_.rows; ++v, ++n) panel += row_mean(v, col_lo, col_hi);
  if (n == 0) return top;
  panel *= 1.0 / n;
  const cv::Vec3d d = panel - above;
  const double dd = d.dot(d);
  if (dd < 100.0) return top;  // no contrast to measure against
  double covered = 0.0;
  for (int v = top - 2; v <= top + 1 && v < filtered_.rows; ++v) {
    covered += std::clamp((row_mean(v, col_lo, col_hi) - above).dot(d) / dd, 0.0, 1.0);
  }
  return top + 2 - covered;
}

const std::vector<PanelDetection>& PanelPipeline::detect(const cv::Mat& bgr) {
  struct Whole final : FrameRegions {
    void need(const cv::Rect&) override {}
  } whole;
  return detect(bgr, whole);
}

const std::vector<PanelDetection>& PanelPipeline::detect(const cv::Mat& bgr, FrameRegions& regions) {
  if (bgr.type() != CV_8UC3 || bgr.size() != size_) {
    throw std::invalid_argument("vision: expected a " + std::to_string(size_.width) + " x " + std::to_string(size_.height) +
                                " BGR image (the calibration's size), got " + std::to_string(bgr.cols) + " x " +
                                std::to_string(bgr.rows) + " with " + std::to_string(bgr.channels()) + " channel(s)");
  }
  const int side_rows = std::min(config_.side_rows, horizon_);
  const Region sides = region(cv::Rect(0, horizon_ - side_rows, size_.width, side_rows));
  regions.need(sides.source);
  filter_region(bgr, sides);
  label_rows(filtered_, hsv_, labels_, horizon_ - side_rows, horizon_);
  find_sides();
  const double below_per_above = (config_.camera_height_m - config_.panel_bottom_m) / (config_.panel_top_m - config_.camera_height_m);
  for (PanelDetection& d : panels_) {
    const PixelRule& rule = rules_[static_cast<std::size_t>(d.colour)];
    // The nearest visible point, where the panel is tallest, is at one of its ends: measure the top edge at
    // both ends (one column in from each side keeps the blurred sides out of the mean) and, the edge being
    // a straight line in the undistorted image, extrapolate it to the taller end's side.
    const int width = d.right_px - d.left_px;
    const int inset = width >= 2 * config_.strip_width_px + 2 ? 1 : 0;
    const int strip = std::min(config_.strip_width_px, width - 2 * inset);
    const int lo = d.left_px + inset;
    const int hi = d.right_px - inset;
    // Each end's strip, or one for both ends of a narrow panel; at least kMinRegionWidth wide.
    auto wide = [&](int x0, int x1) {
      const int grow = std::max(kMinRegionWidth - (x1 - x0), 0);
      return Strip{cv::Rect(x0 - grow / 2, 0, x1 - x0 + grow, horizon_) & cv::Rect(0, 0, size_.width, horizon_), horizon_};
    };
    Strip left_strip = hi - lo <= kOneStripPx ? wide(lo, hi) : wide(lo, lo + strip);
    Strip right_strip = hi - lo <= kOneStripPx ? left_strip : wide(hi - strip, hi);
    Strip& right_end = hi - lo <= kOneStripPx ? left_strip : right_strip;
    Scan left_scan{bgr, regions, left_strip};
    const double top_left = scan_top(lo, lo + strip, rule, left_scan);
    Scan right_scan{bgr, regions, right_end};
    const double top_right = scan_top(hi - strip, hi, rule, right_scan);
    const double centre_left = lo + 0.5 * strip;
    const double centre_right = hi - 0.5 * strip;
    double top = std::min(top_left, top_right);
    if (centre_right - centre_left >= 3.0 && top > 0.0) {
      const double slope = (top_right - top_left) / (centre_right - centre_left);
      top = top_left <= top_right ? top_left - slope * (centre_left - d.left_px) : top_right + slope * (d.right_px - centre_right);
      top = std::max(0.0, top);
    }
    top = std::min(top, static_cast<double>(horizon_));
    d.top_px = static_cast<int>(std::lround(top));
    d.above_horizon_px = horizon_ - d.top_px;
    const double bottom = std::min(static_cast<double>(size_.height), horizon_ + (horizon_ - top) * below_per_above);
    d.height_px = static_cast<int>(std::lround(bottom)) - d.top_px;
  }
  // A panel whose colour does not reach above the horizon is no panel (a floor reflection at the horizon).
  panels_.erase(std::remove_if(panels_.begin(), panels_.end(), [](const PanelDetection& d) { return d.above_horizon_px <= 0; }),
                panels_.end());
  return panels_;
}

void perceptual_vector(const VisionConfig& config, const std::vector<std::vector<PanelDetection>>& cameras,
                       Eigen::VectorXf& out) {
  const int per_camera = config.bins_per_camera();
  out.setZero(per_camera * static_cast<int>(cameras.size()));
  std::array<int, kPanelColours> offset{};
  for (int c = 1; c < kPanelColours; ++c) {
    offset[static_cast<std::size_t>(c)] = offset[static_cast<std::size_t>(c - 1)] + config.bins[static_cast<std::size_t>(c - 1)];
  }
  for (std::size_t cam = 0; cam < cameras.size(); ++cam) {
    std::array<int, kPanelColours> used{};
    for (const PanelDetection& d : cameras[cam]) {
      const auto c = static_cast<std::size_t>(d.colour);
      if (used[c] >= config.bins[c]) continue;
      out[static_cast<Eigen::Index>(cam) * per_camera + offset[c] + used[c]++] = static_cast<float>(d.height_px);
    }
  }
}

}  // namespace wmaze::vision
