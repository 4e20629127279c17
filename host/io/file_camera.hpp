// Replay: the images of a folder in name order, or the frames of a video file (OpenCV).
#pragma once

#include <filesystem>
#include <vector>

#include "camera_source.hpp"
#include "codecs/codecs.hpp"

namespace wmaze::io {

class FileCamera final : public CameraSource {
 public:
  // A folder: its .png/.jpg/.jpeg/.bmp/.ppm/.tif files sorted by name. A file: a video OpenCV can decode.
  // Throws CameraError when the path is missing, holds no images, or the video cannot be opened.
  explicit FileCamera(const std::filesystem::path& path);

  [[nodiscard]] const std::vector<std::filesystem::path>& files() const { return files_; }

 protected:
  bool do_grab(cv::Mat& bgr) override;
  [[nodiscard]] std::string do_describe() const override;

 private:
  std::filesystem::path path_;
  std::vector<std::filesystem::path> files_;
  std::size_t next_ = 0;
  codecs::VideoReader video_;
};

}  // namespace wmaze::io
