// OpenCV's image and video codecs, loaded when first used.
//
// Debian's libopencv_imgcodecs and libopencv_videoio need about 230 shared libraries between them (GDAL, GDCM,
// OpenEXR, FFmpeg, GStreamer...). Loading and relocating those took 0.1-0.2 s at every start of a program that
// linked them, also when the command read no image: `wmaze --version`, each trial process of a test, each MPI
// rank. So the programs do not link them. A plugin that does, lib/wmaze/libwmaze_codecs.so beside the program's
// bin/ folder, is opened by the first call here (docs/performance.md §4).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace wmaze::codecs {

// The plugin cannot be found or opened: the message names the file looked for.
class CodecsMissing : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// As cv::imread, cv::imwrite and cv::imencode (the same flags and parameters, from opencv2/imgcodecs.hpp).
[[nodiscard]] cv::Mat imread(const std::string& file, int flags);
[[nodiscard]] bool imwrite(const std::string& file, const cv::Mat& image, const std::vector<int>& params = {});
[[nodiscard]] bool imencode(const std::string& ext, const cv::Mat& image, std::vector<std::uint8_t>& out,
                            const std::vector<int>& params = {});

// A video file read frame by frame (cv::VideoCapture).
class VideoReader {
 public:
  VideoReader() = default;
  ~VideoReader();
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  // False when OpenCV cannot open the file as a video.
  bool open(const std::string& file);
  [[nodiscard]] bool is_open() const { return handle_ != nullptr; }
  // The next frame (BGR); false at the end.
  bool read(cv::Mat& frame);

 private:
  void* handle_ = nullptr;
};

// Where the plugin is looked for: lib/wmaze/libwmaze_codecs.so beside the running program's folder.
[[nodiscard]] std::filesystem::path plugin_path();

}  // namespace wmaze::codecs
