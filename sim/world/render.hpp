// Rendered RGB cameras: the arena as a wide-angle camera sees it from any pose, with ground truth per panel.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "blob_finder.hpp"
#include "geometry.hpp"
#include "render_lens.hpp"
#include "rng.hpp"
#include "scenario.hpp"

namespace wmaze::world {

// The light of one frame: a gain on every channel and the tint of a colour temperature (6500 K: none).
struct Lighting {
  double exposure = 1.0;
  double colour_temperature_k = 6500.0;
};
// Uniform draws from the scenario's ranges (render.lighting).
[[nodiscard]] Lighting draw_lighting(const RenderParams& params, Rng& rng);

// One panel in one rendered image. Pixel edges as the blob finder has them: column 0 spans [0, 1), so a
// W-pixel row spans [0, W].
struct PanelTruth {
  int panel = 0;  // index into Scenario::panels
  Colour colour = Colour::kBlue;
  // The bounding box of the panel's visible part in the distorted image the camera delivers, clipped.
  double left_px = 0.0;
  double right_px = 0.0;
  double top_px = 0.0;
  double bottom_px = 0.0;
  // The same panel in the undistorted (pinhole) image: the blob finder's blob, when it sees the panel.
  bool in_pinhole = false;
  Blob pinhole{};
  // The pinhole blob is clipped neither by the image's sides nor by its top.
  bool fully_visible = false;
};

// Per camera: walls, panels (black strips above green and yellow), floor with the platform's patch and the
// room above, ray-cast once per column into an undistorted canvas wide enough for the lens, then warped
// through the lens by cv::remap with a map made once; then blur, vignetting, exposure, tint and sensor noise
// (Gaussian, read at a random offset from a field drawn once per camera).
// Frames are CV_8UC3 in OpenCV's BGR order.
class Renderer {
 public:
  explicit Renderer(const Scenario& scenario);  // throws ScenarioError for a lens that folds the image
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  [[nodiscard]] int camera_count() const { return static_cast<int>(cameras_.size()); }
  [[nodiscard]] const LensModel& lens(int camera) const;
  [[nodiscard]] const RenderParams& params() const { return params_; }

  // The image camera `camera` takes at the pose. Noise draws come from `noise` (nothing is drawn when the
  // scenario has no noise). rows > 0 renders only the first `rows` rows (the rest is black): all a consumer
  // of the top half needs, at about half the cost.
  void render(const Pose& pose, int camera, const Lighting& lighting, Rng& noise, cv::Mat& bgr, int rows = 0);
  // The same image drawn piecewise, for a consumer that reads only parts of it (vision::FrameRegions):
  // start_frame() draws from `noise` what render() draws; each draw_region() then fills the pixels of a
  // rectangle exactly as render() fills them (the canvas columns it needs are cast once a frame). Pixels
  // outside the regions drawn keep whatever bgr held. bgr must stay the same Mat until the next start_frame()
  // of that camera.
  void start_frame(const Pose& pose, int camera, const Lighting& lighting, Rng& noise, cv::Mat& bgr, int rows = 0);
  void draw_region(int camera, const cv::Rect& region);
  // The regions drawn since the camera's last start_frame() (they may overlap).
  [[nodiscard]] const std::vector<cv::Rect>& drawn(int camera) const;
  // Every panel visible in that image, left to right in the undistorted image.
  [[nodiscard]] std::vector<PanelTruth> truth(const Pose& pose, int camera) const;

 private:
  struct CameraData;
  struct PanelOnWall {  // a panel as an interval along its wall
    double s_a = 0.0;
    double s_b = 0.0;
    int index = 0;
  };
  struct WallPanels {
    Vec2 unit;
    std::vector<PanelOnWall> panels;
  };
  // Casts canvas columns [col_lo, col_hi), rows [row_lo, row_hi), where the frame has not cast them yet.
  void render_columns(CameraData& cam, int col_lo, int col_hi, int row_lo, int row_hi);

  Scenario scenario_;
  RenderParams params_;
  BlobFinder finder_;
  std::vector<WallPanels> walls_;
  std::vector<std::unique_ptr<CameraData>> cameras_;
};

}  // namespace wmaze::world
