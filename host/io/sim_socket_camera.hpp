// Camera sources for wmaze-sim's rendered cameras over its camera socket (`--camera sim:PATH`).
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "camera_source.hpp"

namespace wmaze::io {

// One camera as the simulator renders it (its exact calibration).
struct SimCameraModel {
  cv::Size image_size;
  double heading_deg = 0.0;
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  cv::Vec<double, 5> distortion{};  // k1 k2 p1 p2 k3
};

// One connection to the socket, shared by the sources of its cameras: each 'I' request brings every camera's
// image of the same moment (the robot's true pose), so a pair is always from one pose.
class SimImageLink {
 public:
  // spec: "sim:PATH" or "unix:PATH". Connects and asks for the cameras' lens models. Throws CameraError.
  explicit SimImageLink(const std::string& spec);
  ~SimImageLink();
  SimImageLink(const SimImageLink&) = delete;
  SimImageLink& operator=(const SimImageLink&) = delete;

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& scenario() const { return scenario_; }
  [[nodiscard]] const std::vector<SimCameraModel>& cameras() const { return cameras_; }
  // A fresh set of images, one per camera (BGR, CV_8UC3, owning its pixels); the simulator's frame index.
  std::uint64_t fetch(std::vector<cv::Mat>& frames);
  // Camera c's image: from the latest set if that camera has not taken it yet, else from a new set.
  void frame_of(int camera, cv::Mat& out);
  [[nodiscard]] std::uint64_t sets() const { return sets_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::string scenario_;
  std::vector<SimCameraModel> cameras_;
  std::vector<cv::Mat> latest_;
  std::vector<bool> taken_;
  std::uint64_t sets_ = 0;
};

// Camera `camera` of a simulator link as a CameraSource.
class SimSocketCamera final : public CameraSource {
 public:
  SimSocketCamera(std::shared_ptr<SimImageLink> link, int camera);

 protected:
  bool do_grab(cv::Mat& bgr) override;
  [[nodiscard]] std::string do_describe() const override;

 private:
  std::shared_ptr<SimImageLink> link_;
  int camera_;
};

}  // namespace wmaze::io
