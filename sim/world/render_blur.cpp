// Separable: each row through the kernel into Q8.8 sums (exact in 16 bits), then the columns into Q16.16 (exact
// in 32 bits), rounded half up to 8 bits: the arithmetic of OpenCV's bit-exact 8-bit Gaussian.
#include "render_blur.hpp"

#include <algorithm>
#include <cassert>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

namespace wmaze::world {

namespace {
int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * n - 2 - i;
  return i;
}
}  // namespace

GaussianBlur8::GaussianBlur8(double sigma_px) : sigma_px_(sigma_px) {
  const int ksize = cvRound(sigma_px * 3 * 2 + 1) | 1;  // OpenCV's size for an 8-bit image
  radius_ = ksize / 2;
  const cv::Mat k = cv::getGaussianKernel(ksize, sigma_px, CV_64F);
  kernel_.resize(static_cast<std::size_t>(ksize));
  int sum = 0;
  for (int i = 0; i < ksize; ++i) {
    kernel_[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(cvRound(k.at<double>(i) * 256.0));
    sum += kernel_[static_cast<std::size_t>(i)];
  }
  kernel_[static_cast<std::size_t>(radius_)] = static_cast<std::uint16_t>(kernel_[static_cast<std::size_t>(radius_)] + 256 - sum);
  // Ours only where it gives OpenCV's bytes: a random image, a thin one and a tiny one.
  own_ = true;
  cv::RNG rng(0x6B1);
  for (const cv::Size size : {cv::Size(61, 37), cv::Size(3, 50), cv::Size(1, 2)}) {
    cv::Mat src(size, CV_8UC3), ours(size, CV_8UC3), theirs;
    rng.fill(src, cv::RNG::UNIFORM, 0, 256);
    apply_own(src, ours);
    cv::GaussianBlur(src, theirs, cv::Size(0, 0), sigma_px_, 0.0, cv::BORDER_REFLECT_101 | cv::BORDER_ISOLATED);
    own_ = own_ && cv::norm(ours, theirs, cv::NORM_INF) == 0.0;
  }
}

void GaussianBlur8::apply(const cv::Mat& src, cv::Mat& dst) {
  if (own_) {
    apply_own(src, dst);
  } else {
    cv::GaussianBlur(src, dst, cv::Size(0, 0), sigma_px_, 0.0, cv::BORDER_REFLECT_101 | cv::BORDER_ISOLATED);
  }
}

void GaussianBlur8::apply_own(const cv::Mat& src, cv::Mat& dst) {
  assert(src.type() == CV_8UC3 && dst.type() == CV_8UC3 && src.size() == dst.size());
  constexpr int cn = 3;
  const int r = radius_;
  const int w = src.cols;
  const int n = w * cn;
  const int taps = 2 * r + 1;
  row_.resize(static_cast<std::size_t>((w + 2 * r) * cn));
  horizontal_.resize(static_cast<std::size_t>(src.rows) * static_cast<std::size_t>(n));
  for (int v = 0; v < src.rows; ++v) {
    const std::uint8_t* s = src.ptr<std::uint8_t>(v);
    std::uint8_t* p = row_.data();
    for (int u = -r; u < w + r; ++u) {
      const int from = reflect101(u, w);
      for (int c = 0; c < cn; ++c) p[(u + r) * cn + c] = s[from * cn + c];
    }
    std::uint16_t* h = horizontal_.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(n);
    int k = 0;
    for (; k + 8 <= n; k += 8) {
      cv::v_uint16x8 acc = cv::v_setzero_u16();
      for (int j = 0; j < taps; ++j) acc += cv::v_load_expand(p + k + j * cn) * cv::v_setall_u16(kernel_[static_cast<std::size_t>(j)]);
      cv::v_store(h + k, acc);
    }
    for (; k < n; ++k) {
      unsigned acc = 0;
      for (int j = 0; j < taps; ++j) acc += static_cast<unsigned>(kernel_[static_cast<std::size_t>(j)]) * p[k + j * cn];
      h[k] = static_cast<std::uint16_t>(acc);
    }
  }
  const cv::v_uint32x4 half = cv::v_setall_u32(1U << 15);
  std::vector<const std::uint16_t*>& rows = taps_;
  rows.resize(static_cast<std::size_t>(taps));
  for (int v = 0; v < src.rows; ++v) {
    for (int i = 0; i < taps; ++i) {
      rows[static_cast<std::size_t>(i)] =
          horizontal_.data() + static_cast<std::size_t>(reflect101(v + i - r, src.rows)) * static_cast<std::size_t>(n);
    }
    std::uint8_t* o = dst.ptr<std::uint8_t>(v);
    int k = 0;
    for (; k + 16 <= n; k += 16) {
      cv::v_uint32x4 a0 = half, a1 = half, a2 = half, a3 = half;
      for (int i = 0; i < taps; ++i) {
        const cv::v_uint16x8 kv = cv::v_setall_u16(kernel_[static_cast<std::size_t>(i)]);
        cv::v_uint32x4 m0, m1, m2, m3;
        cv::v_mul_expand(cv::v_load(rows[static_cast<std::size_t>(i)] + k), kv, m0, m1);
        cv::v_mul_expand(cv::v_load(rows[static_cast<std::size_t>(i)] + k + 8), kv, m2, m3);
        a0 += m0;
        a1 += m1;
        a2 += m2;
        a3 += m3;
      }
      const cv::v_uint16x8 lo = cv::v_pack(cv::v_shr<16>(a0), cv::v_shr<16>(a1));
      const cv::v_uint16x8 hi = cv::v_pack(cv::v_shr<16>(a2), cv::v_shr<16>(a3));
      cv::v_store(o + k, cv::v_pack(lo, hi));
    }
    for (; k < n; ++k) {
      std::uint32_t acc = 1U << 15;
      for (int i = 0; i < taps; ++i) acc += static_cast<std::uint32_t>(kernel_[static_cast<std::size_t>(i)]) * rows[static_cast<std::size_t>(i)][k];
      o[k] = static_cast<std::uint8_t>(std::min<std::uint32_t>(acc >> 16, 255));
    }
  }
}

}  // namespace wmaze::world
