// What a robot that perceives through camera images can show the live view: its last images with the panels
// found drawn on them. The view asks at most twice a second, from the thread that runs the robot.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace wmaze::view {

class CameraFrames {
 public:
  virtual ~CameraFrames() = default;
  // One BGR image per camera, of the last perception; new images (the caller keeps them).
  [[nodiscard]] virtual std::vector<cv::Mat> annotated_frames() const = 0;
};

}  // namespace wmaze::view
