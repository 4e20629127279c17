// A 3 x 3 median filter for CV_8UC3 images, as cv::medianBlur(src, dst, 3) computes it (edges replicated), but
// vectorised also for images a few pixels wide, which OpenCV filters pixel by pixel.
#pragma once

#include <opencv2/core.hpp>

namespace wmaze::vision {

// dst gets src's size; src and dst must not overlap. scratch holds src with a one-pixel border: kept between
// calls, it is allocated only when it has to grow.
void median3x3(const cv::Mat& src, cv::Mat& dst, cv::Mat& scratch);

}  // namespace wmaze::vision
