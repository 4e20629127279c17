// Panel segmentation (§3.4): undistort, keep the top half, median filter, colour rules, sides, top edges.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "calibration.hpp"
#include "colour_rules.hpp"
#include "vision_config.hpp"

namespace wmaze::vision {

// One panel found in the undistorted image. Pixel edges: column c spans [c, c + 1).
struct PanelDetection {
  PanelColour colour = PanelColour::kBlue;
  int left_px = 0;   // first column
  int right_px = 0;  // one past the last column
  int top_px = 0;    // first row of the panel (0 when it reaches the top of the image)
  int above_horizon_px = 0;  // rows of the panel above the horizon (the bottom of the top half)
  int height_px = 0;  // its full height, from the panel geometry (VisionConfig), bottom clipped to the image
};

// What detect() reads of a frame, asked for before it reads it: a renderer can draw only these pixels.
class FrameRegions {
 public:
  // The frame's pixels in `distorted` (frame coordinates, inside the frame) are needed now.
  virtual void need(const cv::Rect& distorted) = 0;

 protected:
  ~FrameRegions() = default;
};

// One camera's pipeline. Frames are CV_8UC3 BGR of the calibration's size. The undistorted image keeps the
// calibration's focal lengths with the principal point moved to the image centre, so the top half is the
// part above the horizon. Scratch buffers are kept between frames: one pipeline per thread.
class PanelPipeline {
 public:
  PanelPipeline(const VisionConfig& config, const CameraCalibration& calibration);

  // The panels in the frame, left to right. Throws std::invalid_argument for a frame of the wrong size/type.
  // Only what the panels need is undistorted and filtered: the rows above the horizon that decide the sides
  // (side_rows), then, per panel, the columns its top edges are scanned in.
  const std::vector<PanelDetection>& detect(const cv::Mat& bgr);
  // The same, with `regions` told each part of the frame before it is read (bgr is filled in meanwhile).
  const std::vector<PanelDetection>& detect(const cv::Mat& bgr, FrameRegions& regions);

  // The colour labels of the whole top half (0 none, 1 + colour), for people: all of it undistorted and filtered.
  [[nodiscard]] cv::Mat top_half_labels(const cv::Mat& bgr) const;
  // The whole frame undistorted (for people; detect() undistorts only the top half).
  [[nodiscard]] cv::Mat undistort_full(const cv::Mat& bgr) const;
  [[nodiscard]] const cv::Matx33d& undistorted_camera_matrix() const { return new_k_; }
  [[nodiscard]] int horizon_row() const { return horizon_; }
  [[nodiscard]] cv::Size image_size() const { return size_; }
  // Rows of the (distorted) frame the top half is made from: a camera may deliver only these.
  [[nodiscard]] int source_rows() const { return source_rows_; }
  [[nodiscard]] const VisionConfig& config() const { return config_; }

 private:
  struct Region {  // a part of the top half and the part of the frame its filtered pixels are made from
    cv::Rect top;
    cv::Rect source;
  };
  // The filtered pixels of `top` exact (as if the whole top half were filtered), read through a margin.
  [[nodiscard]] Region region(const cv::Rect& top) const;
  void filter_region(const cv::Mat& bgr, const Region& r);
  struct Strip {  // columns of the top half filtered on demand, from the horizon up
    cv::Rect cols;
    int filtered_from = 0;  // rows [filtered_from, horizon) are filtered
  };
  struct Scan {
    const cv::Mat& bgr;
    FrameRegions& regions;
    Strip& strip;
  };
  void filter_rows(Scan& scan, int row);
  void label_rows(const cv::Mat& filtered, cv::Mat& hsv, cv::Mat& labels, int row_lo, int row_hi) const;
  void find_sides();
  [[nodiscard]] cv::Vec3d row_mean(int row, int col_lo, int col_hi) const;
  // The top edge (pixel edges, sub-pixel) of the panel in the columns [col_lo, col_hi).
  // Filters the strip's rows as the scan reaches them.
  [[nodiscard]] double scan_top(int col_lo, int col_hi, const PixelRule& rule, Scan& scan);

  VisionConfig config_;
  CameraCalibration calibration_;
  cv::Matx33d new_k_;
  cv::Size size_;
  int horizon_ = 0;
  int source_rows_ = 0;
  std::array<PixelRule, kPanelColours> rules_{};
  cv::Mat map_top_xy_, map_top_frac_;  // remap for the top half only
  cv::Mat map_full_xy_, map_full_frac_;
  cv::Mat map_top_float_;  // the top half's remap in frame pixels (CV_32FC2): what a region reads of the frame
  cv::Mat top_, filtered_, scratch_a_, scratch_b_, padded_, hsv_, labels_;
  std::vector<int> column_label_;
  std::vector<PanelDetection> panels_;
};

// The perceptual vector of one or more cameras (docs/experiments.md §2 bins): per camera, panels taken left to
// right go, as their height in pixels, into the first empty bin of their colour; full colours drop the rest;
// cameras are concatenated in the order given. out gets cameras * bins_per_camera() entries.
void perceptual_vector(const VisionConfig& config, const std::vector<std::vector<PanelDetection>>& cameras,
                       Eigen::VectorXf& out);

}  // namespace wmaze::vision
