// Overlay drawing with OpenCV's primitives.
#include "overlay.hpp"

#include <array>
#include <opencv2/imgproc.hpp>
#include <string>

namespace wmaze::vision {

namespace {
cv::Scalar display_colour(PanelColour c) {  // BGR
  static constexpr std::array<std::array<double, 3>, kPanelColours> kColours{
      {{255.0, 90.0, 0.0}, {0.0, 220.0, 0.0}, {0.0, 230.0, 255.0}, {0.0, 0.0, 255.0}}};
  const auto& k = kColours[static_cast<std::size_t>(c)];
  return {k[0], k[1], k[2]};
}

void dashed_rect(cv::Mat& img, cv::Point a, cv::Point b, const cv::Scalar& colour) {
  auto dashed_line = [&](cv::Point p, cv::Point q) {
    const cv::Point d = q - p;
    const int len = std::max(std::abs(d.x), std::abs(d.y));
    for (int s = 0; s < len; s += 8) {
      const int e = std::min(s + 4, len);
      cv::line(img, p + d * s / std::max(len, 1), p + d * e / std::max(len, 1), colour, 1);
    }
  };
  dashed_line(a, {b.x, a.y});
  dashed_line({b.x, a.y}, b);
  dashed_line(b, {a.x, b.y});
  dashed_line({a.x, b.y}, a);
}
}  // namespace

cv::Mat draw_overlay(const PanelPipeline& pipeline, const cv::Mat& frame, const std::vector<PanelDetection>& panels,
                     const std::vector<ReferencePanel>& reference) {
  const cv::Mat undistorted = pipeline.undistort_full(frame);
  const cv::Mat labels = pipeline.top_half_labels(frame);
  cv::Mat out(undistorted.rows + labels.rows, undistorted.cols, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat top = out.rowRange(0, undistorted.rows);
  undistorted.copyTo(top);
  const int horizon = pipeline.horizon_row();
  cv::line(top, {0, horizon}, {top.cols - 1, horizon}, cv::Scalar(255, 255, 255), 1);
  for (const ReferencePanel& r : reference) {
    dashed_rect(top, {static_cast<int>(r.left_px), static_cast<int>(r.top_px)},
                {static_cast<int>(r.right_px) - 1, static_cast<int>(r.bottom_px) - 1}, cv::Scalar(255, 255, 255));
  }
  for (const PanelDetection& d : panels) {
    const cv::Scalar c = display_colour(d.colour);
    cv::rectangle(top, {d.left_px, d.top_px}, {d.right_px - 1, d.top_px + d.height_px - 1}, c, 2);
    const std::string text = std::to_string(d.height_px);
    const int y = std::max(12, d.top_px - 4);
    cv::putText(top, text, {d.left_px, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 3);
    cv::putText(top, text, {d.left_px, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, c, 1);
  }
  cv::Mat mask = out.rowRange(undistorted.rows, out.rows);
  for (int v = 0; v < labels.rows; ++v) {
    const auto* l = labels.ptr<std::uint8_t>(v);
    auto* o = mask.ptr<cv::Vec3b>(v);
    for (int u = 0; u < labels.cols; ++u) {
      if (l[u] == 0) continue;
      const cv::Scalar c = display_colour(static_cast<PanelColour>(l[u] - 1));
      o[u] = cv::Vec3b(static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]), static_cast<std::uint8_t>(c[2]));
    }
  }
  for (const PanelDetection& d : panels) {
    cv::rectangle(mask, {d.left_px, d.top_px}, {d.right_px - 1, labels.rows - 1}, cv::Scalar(255, 255, 255), 1);
  }
  cv::putText(mask, "colour mask (top half)", {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(200, 200, 200), 1);
  return out;
}

}  // namespace wmaze::vision
