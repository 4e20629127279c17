// The codecs plugin: OpenCV's imgcodecs and videoio behind the table of plugin_table.hpp.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "plugin_table.hpp"

namespace {

using wmaze::codecs::PluginTable;

cv::Mat read(const std::string& file, int flags) { return cv::imread(file, flags); }

bool write(const std::string& file, const cv::Mat& image, const std::vector<int>& params) {
  return cv::imwrite(file, image, params);
}

bool encode(const std::string& ext, const cv::Mat& image, std::vector<std::uint8_t>& out, const std::vector<int>& params) {
  return cv::imencode(ext, image, out, params);
}

void* video_open(const std::string& file) {
  auto video = std::make_unique<cv::VideoCapture>();
  if (!video->open(file)) return nullptr;
  return video.release();
}

bool video_read(void* video, cv::Mat& frame) { return static_cast<cv::VideoCapture*>(video)->read(frame); }

void video_close(void* video) { delete static_cast<cv::VideoCapture*>(video); }

constexpr PluginTable kTable{wmaze::codecs::kPluginVersion, read, write, encode, video_open, video_read, video_close};

}  // namespace

extern "C" __attribute__((visibility("default"))) const PluginTable* wmaze_codecs_table() { return &kTable; }
