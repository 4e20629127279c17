// io::read_image: one image file as a BGR cv::Mat, or an ImageError naming the file and the reason in our words
// (missing, not an image, outside the sizes the vision pipeline takes); decoder chatter never reaches the terminal.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>

#include "io/camera_source.hpp"

namespace wmaze::io {

// Largest side of an image we read: 8192 px (a 64 Mpixel BGR frame is 192 MB); PNG and JPEG sizes are checked
// before the pixels are decoded.
inline constexpr int kMaxImageSide = 8192;
// Smallest height: the panel pipeline works on the image's top half, which needs a row.
inline constexpr int kMinImageRows = 2;

// A camera error too, so an image folder replayed as a camera reports a bad file the same way.
class ImageError : public CameraError {
 public:
  using CameraError::CameraError;
};

// "" when an image of this size can be read, else why not ("16000 x 12000 is larger than 8192 x 8192 px").
[[nodiscard]] inline std::string image_size_problem(int width, int height) {
  const std::string size = std::to_string(width) + " x " + std::to_string(height);
  if (width > kMaxImageSide || height > kMaxImageSide) {
    return size + " is larger than " + std::to_string(kMaxImageSide) + " x " + std::to_string(kMaxImageSide) + " px";
  }
  if (width < 1 || height < kMinImageRows) {
    return size + " is too small: the panel pipeline needs at least 1 x " + std::to_string(kMinImageRows) + " px";
  }
  return {};
}

[[nodiscard]] cv::Mat read_image(const std::filesystem::path& path);

}  // namespace wmaze::io
