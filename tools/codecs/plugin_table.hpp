// The table of functions the codecs plugin exports (codecs_plugin.cpp) and the loader reads (codecs.cpp). Both
// are built together from this header, so a version number is enough to refuse a stale plugin.
#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace wmaze::codecs {

inline constexpr int kPluginVersion = 1;

struct PluginTable {
  int version;
  cv::Mat (*imread)(const std::string& file, int flags);
  bool (*imwrite)(const std::string& file, const cv::Mat& image, const std::vector<int>& params);
  bool (*imencode)(const std::string& ext, const cv::Mat& image, std::vector<std::uint8_t>& out,
                   const std::vector<int>& params);
  void* (*video_open)(const std::string& file);  // nullptr: not a video
  bool (*video_read)(void* video, cv::Mat& frame);
  void (*video_close)(void* video);
};

}  // namespace wmaze::codecs

// The one symbol the plugin exports.
extern "C" const wmaze::codecs::PluginTable* wmaze_codecs_table();
