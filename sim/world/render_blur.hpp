// The renderer's lens blur: OpenCV's 8-bit Gaussian blur (its bit-exact fixed point, edges reflected inside the
// image given), without its per-call set-up, 16 bytes at a time; it checks itself against OpenCV once.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace wmaze::world {

class GaussianBlur8 {
 public:
  explicit GaussianBlur8(double sigma_px);
  // The pixels (an image edge counts as an edge) a blurred pixel reads, each side.
  [[nodiscard]] int reach() const { return radius_; }
  // dst = cv::GaussianBlur(src, sigma, BORDER_REFLECT_101 | BORDER_ISOLATED), bit for bit; CV_8UC3, src and
  // dst of the same size, not overlapping.
  void apply(const cv::Mat& src, cv::Mat& dst);
  // Whether apply() runs its own loops (they gave OpenCV's bytes at construction) or calls OpenCV.
  [[nodiscard]] bool own_loops() const { return own_; }

 private:
  void apply_own(const cv::Mat& src, cv::Mat& dst);
  double sigma_px_;
  int radius_ = 0;
  std::vector<std::uint16_t> kernel_;  // Q8.8, summing to 256: OpenCV's 8-bit kernel
  bool own_ = false;                   // the check at construction matched OpenCV
  std::vector<std::uint8_t> row_;      // one source row with its reflected edges
  std::vector<std::uint16_t> horizontal_;
  std::vector<const std::uint16_t*> taps_;  // the rows of horizontal_ one output row reads
};

}  // namespace wmaze::world
