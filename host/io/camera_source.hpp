// One interface for every camera: FireWire (libdc1394), image files or a video, and simulator frames.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

namespace wmaze::io {

// A camera could not be found, opened or read: the message says which and what to do about it.
class CameraError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Frames are CV_8UC3 in OpenCV's BGR order. grab() checks what every backend delivers in one place.
class CameraSource {
 public:
  virtual ~CameraSource() = default;
  CameraSource() = default;
  CameraSource(const CameraSource&) = delete;
  CameraSource& operator=(const CameraSource&) = delete;

  // The next frame; false when a replay has no more frames. Throws CameraError when the camera fails.
  bool grab(cv::Mat& bgr);
  [[nodiscard]] std::string describe() const { return do_describe(); }
  [[nodiscard]] std::int64_t frames() const { return frames_; }

 protected:
  virtual bool do_grab(cv::Mat& bgr) = 0;
  [[nodiscard]] virtual std::string do_describe() const = 0;

 private:
  std::int64_t frames_ = 0;
};

// --camera dc1394:GUID | dc1394:INDEX | dc1394 | files:DIR | files:VIDEO | sim:ENDPOINT
struct CameraSpec {
  enum class Kind { kDc1394, kFiles, kSim };
  Kind kind = Kind::kFiles;
  std::string argument;  // GUID or index (empty: the first camera), path, or endpoint
};
// Throws CameraError naming the option and the accepted forms.
[[nodiscard]] CameraSpec parse_camera_spec(const std::string& text);

// The camera of a dc1394 or files spec, opened (throws CameraError when it cannot be); nullptr for sim:, whose
// frames come from a simulator the caller sets up (its socket, or a renderer of its own).
[[nodiscard]] std::unique_ptr<CameraSource> open_camera(const CameraSpec& spec);

}  // namespace wmaze::io
