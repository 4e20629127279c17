// sim::CameraServer: the answers of wmaze-sim's camera socket (DIR/camera.sock), one per request byte: the
// blob-finder vector ('F'), both cameras' rendered images ('I') and the cameras' lens models ('C').
//
// Wire format (little-endian; docs/sil.md "Camera"):
//   'F' -> u32 n, n x float32: the blob-finder perceptual vector at the true pose.
//   'I' -> u32 cameras, u32 width, u32 height, u32 format (1 = 8-bit BGR, rows top to bottom, no padding),
//          u64 frame index, then cameras x height x width x 3 bytes, the cameras in the scenario's order,
//          rendered at the true pose. Frame k's lighting and noise come from a stream seeded by (seed, k) only,
//          so the same seed gives the same frames in the same order. cameras = 0: the scenario cannot be
//          rendered; u32 length and a UTF-8 message follow instead of the images.
//   'C' -> u32 length, UTF-8 JSON {"scenario", "protocol": 1, "cameras": [{"width_px", "height_px",
//          "heading_deg", "camera_matrix": [9, row-major], "distortion": [k1, k2, p1, p2, k3]}]} (the exact
//          calibration of each rendered camera, what `wmaze render` writes beside its images).
//   Any other byte is ignored.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/world/blob_finder.hpp"
#include "sim/world/geometry.hpp"
#include "sim/world/scenario.hpp"

namespace wmaze::world {
class Renderer;
}

namespace wmaze::sim {

inline constexpr std::uint32_t kImageFormatBgr8 = 1;
inline constexpr int kImageHeaderBytes = 24;
inline constexpr int kCameraProtocolVersion = 1;

class CameraServer {
 public:
  // seed: the lighting and noise streams of the rendered frames. The renderer is made on the first 'I' or 'C'.
  CameraServer(const world::Scenario& scenario, std::uint64_t seed);
  ~CameraServer();
  CameraServer(const CameraServer&) = delete;
  CameraServer& operator=(const CameraServer&) = delete;

  // Appends the answer to `request` at `pose` to `out`; false (nothing appended) for an unknown request.
  bool answer(char request, const world::Pose& pose, std::vector<std::uint8_t>& out);

  [[nodiscard]] int perception_size() const { return finder_.size(); }
  [[nodiscard]] std::uint64_t vectors_served() const { return vectors_; }
  [[nodiscard]] std::uint64_t images_served() const { return images_; }

 private:
  // The renderer, or null with error_ set when the scenario cannot be rendered.
  world::Renderer* renderer();
  void answer_vector(const world::Pose& pose, std::vector<std::uint8_t>& out);
  void answer_images(const world::Pose& pose, std::vector<std::uint8_t>& out);
  void answer_info(std::vector<std::uint8_t>& out);

  world::Scenario scenario_;
  std::uint64_t seed_;
  world::BlobFinder finder_;
  std::unique_ptr<world::Renderer> renderer_;
  bool renderer_tried_ = false;
  std::string error_;
  std::uint64_t vectors_ = 0;
  std::uint64_t images_ = 0;  // image sets served = the index of the next frame
};

}  // namespace wmaze::sim
