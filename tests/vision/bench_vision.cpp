// Benchmark of the vision pipeline on pairs of 640 x 480 frames (and of the renderer), on one core.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <vector>

#include "sim/world/render.hpp"
#include "sim/world/world.hpp"
#include "vision/panel_pipeline.hpp"
#include "vision_test_util.hpp"

namespace {

using namespace wmaze;

struct Pairs {
  world::Scenario scenario = vision::testing::lab();
  world::Renderer renderer{scenario};
  std::vector<std::array<cv::Mat, 2>> frames;
  std::vector<world::Pose> poses;
  Pairs() {
    world::Rng rng(2008);
    for (int i = 0; i < 32; ++i) {
      poses.push_back(world::random_pose(scenario, rng));
      std::array<cv::Mat, 2> pair;
      for (int c = 0; c < 2; ++c) renderer.render(poses.back(), c, world::draw_lighting(renderer.params(), rng), rng, pair[static_cast<std::size_t>(c)]);
      frames.push_back(pair);
    }
  }
};

Pairs& pairs() {
  static Pairs p;  // built once, read-only afterwards
  return p;
}

// Undistort, top half, median passes, colour rules, sides, tops, for both cameras, then the 36-D vector.
void BM_PipelinePair(benchmark::State& state) {
  cv::setNumThreads(1);
  Pairs& p = pairs();
  const vision::VisionConfig config = vision::testing::lab_config();
  vision::PanelPipeline left(config, vision::testing::calibration_of(p.renderer.lens(0)));
  vision::PanelPipeline right(config, vision::testing::calibration_of(p.renderer.lens(1)));
  std::vector<std::vector<vision::PanelDetection>> found(2);
  Eigen::VectorXf v;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& pair = p.frames[i++ % p.frames.size()];
    found[0] = left.detect(pair[0]);
    found[1] = right.detect(pair[1]);
    vision::perceptual_vector(config, found, v);
    benchmark::DoNotOptimize(v.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetLabel("items = pairs of 640x480 frames");
}
BENCHMARK(BM_PipelinePair)->Unit(benchmark::kMillisecond);

// Rendering a pair with the lab's lens, lighting, blur and noise (what the rendered-camera robot pays per step).
void BM_RenderPair(benchmark::State& state) {
  cv::setNumThreads(1);
  Pairs& p = pairs();
  world::Rng rng(1);
  cv::Mat frame;
  std::size_t i = 0;
  for (auto _ : state) {
    const world::Pose& pose = p.poses[i++ % p.poses.size()];
    for (int c = 0; c < 2; ++c) {
      p.renderer.render(pose, c, world::draw_lighting(p.renderer.params(), rng), rng, frame);
      benchmark::DoNotOptimize(frame.data);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_RenderPair)->Unit(benchmark::kMillisecond);

// What the rendered-camera robot does per step: render only the rows the pipelines need, then segment.
void BM_RenderAndSegmentPairTopHalf(benchmark::State& state) {
  cv::setNumThreads(1);
  Pairs& p = pairs();
  const vision::VisionConfig config = vision::testing::lab_config();
  std::vector<vision::PanelPipeline> pipes;
  for (int c = 0; c < 2; ++c) pipes.emplace_back(config, vision::testing::calibration_of(p.renderer.lens(c)));
  world::Rng rng(1);
  cv::Mat frame;
  std::vector<std::vector<vision::PanelDetection>> found(2);
  Eigen::VectorXf v;
  std::size_t i = 0;
  for (auto _ : state) {
    const world::Pose& pose = p.poses[i++ % p.poses.size()];
    for (std::size_t c = 0; c < 2; ++c) {
      p.renderer.render(pose, static_cast<int>(c), world::draw_lighting(p.renderer.params(), rng), rng, frame, pipes[c].source_rows());
      found[c] = pipes[c].detect(frame);
    }
    vision::perceptual_vector(config, found, v);
    benchmark::DoNotOptimize(v.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetLabel("source rows " + std::to_string(pipes[0].source_rows()));
}
BENCHMARK(BM_RenderAndSegmentPairTopHalf)->Unit(benchmark::kMillisecond);

// What the rendered-camera robot does per step since the pipeline says what it reads: render only those pixels.
void BM_RenderOnDemandAndSegmentPair(benchmark::State& state) {
  cv::setNumThreads(1);
  Pairs& p = pairs();
  const vision::VisionConfig config = vision::testing::lab_config();
  std::vector<vision::PanelPipeline> pipes;
  for (int c = 0; c < 2; ++c) pipes.emplace_back(config, vision::testing::calibration_of(p.renderer.lens(c)));
  struct Draw final : vision::FrameRegions {
    world::Renderer* renderer = nullptr;
    int camera = 0;
    std::int64_t pixels = 0;
    std::int64_t regions = 0;
    void need(const cv::Rect& r) override {
      renderer->draw_region(camera, r);
      pixels += r.area();
      ++regions;
    }
  } draw;
  draw.renderer = &p.renderer;
  world::Rng rng(1);
  std::array<cv::Mat, 2> frames;
  std::vector<std::vector<vision::PanelDetection>> found(2);
  Eigen::VectorXf v;
  std::size_t i = 0;
  for (auto _ : state) {
    const world::Pose& pose = p.poses[i++ % p.poses.size()];
    for (std::size_t c = 0; c < 2; ++c) {
      draw.camera = static_cast<int>(c);
      p.renderer.start_frame(pose, draw.camera, world::draw_lighting(p.renderer.params(), rng), rng, frames[c], pipes[c].source_rows());
      found[c] = pipes[c].detect(frames[c], draw);
    }
    vision::perceptual_vector(config, found, v);
    benchmark::DoNotOptimize(v.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["px_per_frame"] = static_cast<double>(draw.pixels) / (2.0 * static_cast<double>(state.iterations()));
  state.counters["regions_per_frame"] = static_cast<double>(draw.regions) / (2.0 * static_cast<double>(state.iterations()));
}
BENCHMARK(BM_RenderOnDemandAndSegmentPair)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
