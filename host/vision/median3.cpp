// The median of 9 by OpenCV's sorting network (19 min/max pairs), 16 bytes at a time with its universal intrinsics.
#include "median3.hpp"

#include <algorithm>
#include <cassert>
#include <opencv2/core/hal/intrin.hpp>

namespace wmaze::vision {

namespace {

template <typename T, typename Min, typename Max>
T median9(T p0, T p1, T p2, T p3, T p4, T p5, T p6, T p7, T p8, Min mn, Max mx) {
  auto op = [&](T& a, T& b) {
    const T t = a;
    a = mn(a, b);
    b = mx(t, b);
  };
  op(p1, p2); op(p4, p5); op(p7, p8); op(p0, p1);
  op(p3, p4); op(p6, p7); op(p1, p2); op(p4, p5);
  op(p7, p8); op(p0, p3); op(p5, p8); op(p4, p7);
  op(p3, p6); op(p1, p4); op(p2, p5); op(p4, p7);
  op(p4, p2); op(p6, p4); op(p4, p2);
  return p4;
}

}  // namespace

void median3x3(const cv::Mat& src, cv::Mat& dst, cv::Mat& scratch) {
  assert(src.type() == CV_8UC3);
  dst.create(src.size(), src.type());
  assert(src.data != dst.data);
  // Edges replicated once, so every pixel has its eight neighbours and the rows are filtered 16 bytes at a time.
  if (scratch.type() != CV_8UC3 || scratch.rows < src.rows + 2 || scratch.cols < src.cols + 2) {
    scratch.create(std::max(scratch.rows, src.rows + 2), std::max(scratch.cols, src.cols + 2), CV_8UC3);
  }
  cv::Mat padded = scratch(cv::Rect(0, 0, src.cols + 2, src.rows + 2));
  cv::copyMakeBorder(src, padded, 1, 1, 1, 1, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  constexpr int cn = 3;
  constexpr int kLanes = 16;
  const int n = src.cols * cn;
  for (int v = 0; v < src.rows; ++v) {
    const std::uint8_t* a = padded.ptr<std::uint8_t>(v) + cn;
    const std::uint8_t* b = padded.ptr<std::uint8_t>(v + 1) + cn;
    const std::uint8_t* c = padded.ptr<std::uint8_t>(v + 2) + cn;
    std::uint8_t* o = dst.ptr<std::uint8_t>(v);
    if (n < kLanes) {
      auto mn = [](int x, int y) { return std::min(x, y); };
      auto mx = [](int x, int y) { return std::max(x, y); };
      for (int k = 0; k < n; ++k) {
        o[k] = static_cast<std::uint8_t>(median9<int>(a[k - cn], a[k], a[k + cn], b[k - cn], b[k], b[k + cn], c[k - cn], c[k],
                                                      c[k + cn], mn, mx));
      }
      continue;
    }
    auto vector = [&](int k) {
      auto mn = [](const cv::v_uint8x16& x, const cv::v_uint8x16& y) { return cv::v_min(x, y); };
      auto mx = [](const cv::v_uint8x16& x, const cv::v_uint8x16& y) { return cv::v_max(x, y); };
      cv::v_store(o + k, median9(cv::v_load(a + k - cn), cv::v_load(a + k), cv::v_load(a + k + cn), cv::v_load(b + k - cn),
                                 cv::v_load(b + k), cv::v_load(b + k + cn), cv::v_load(c + k - cn), cv::v_load(c + k),
                                 cv::v_load(c + k + cn), mn, mx));
    };
    int k = 0;
    for (; k + kLanes <= n; k += kLanes) vector(k);
    if (k < n) vector(n - kLanes);  // the last bytes, overlapping the previous vector
  }
}

}  // namespace wmaze::vision
