// Image folders and videos as cameras.
#include "file_camera.hpp"

#include <algorithm>
#include <cctype>

#include "io/image_file.hpp"

namespace wmaze::io {

namespace fs = std::filesystem;

FileCamera::FileCamera(const fs::path& path) : path_(path) {
  if (!fs::exists(path)) throw CameraError("files:" + path.string() + ": no such folder or video");
  if (fs::is_directory(path)) {
    for (const auto& e : fs::directory_iterator(path)) {
      if (!e.is_regular_file()) continue;
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".ppm" || ext == ".tif" || ext == ".tiff") {
        files_.push_back(e.path());
      }
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw CameraError("files:" + path.string() + ": the folder holds no images (.png, .jpg, .bmp, .ppm, .tif)");
    return;
  }
  if (!video_.open(path.string())) throw CameraError("files:" + path.string() + ": not a video OpenCV can open");
}

bool FileCamera::do_grab(cv::Mat& bgr) {
  if (video_.is_open()) return video_.read(bgr);
  if (next_ >= files_.size()) return false;
  const fs::path& f = files_[next_++];
  bgr = read_image(f);
  return true;
}

std::string FileCamera::do_describe() const {
  if (video_.is_open()) return "video " + path_.string();
  return "images in " + path_.string() + " (" + std::to_string(files_.size()) + ")";
}

}  // namespace wmaze::io
