// The overlay a person checks at a glance: the undistorted frame with the panels found, and the colour mask.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "panel_pipeline.hpp"

namespace wmaze::vision {

// A reference box (e.g. ground truth) in the undistorted image, drawn in white for comparison.
struct ReferencePanel {
  PanelColour colour = PanelColour::kBlue;
  double left_px = 0.0;
  double right_px = 0.0;
  double top_px = 0.0;
  double bottom_px = 0.0;
};

// Top: the undistorted frame, the horizon, each panel's box (its colour; top edge found, bottom from the
// geometry) with its height; reference boxes dashed in white. Bottom: the labels of the top half in the
// panel colours (black: no colour).
[[nodiscard]] cv::Mat draw_overlay(const PanelPipeline& pipeline, const cv::Mat& frame,
                                   const std::vector<PanelDetection>& panels,
                                   const std::vector<ReferencePanel>& reference = {});

}  // namespace wmaze::vision
