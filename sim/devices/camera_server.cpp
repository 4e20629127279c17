// sim::CameraServer: blob-finder vectors, rendered image pairs and lens models for the camera socket.
#include "sim/devices/camera_server.hpp"

#include <cmath>
#include <cstring>
#include <numbers>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "sim/world/render.hpp"

namespace wmaze::sim {

namespace {

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
}

void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int b = 0; b < 8; ++b) out.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
}

void put_text(std::vector<std::uint8_t>& out, const std::string& text) {
  put_u32(out, static_cast<std::uint32_t>(text.size()));
  out.insert(out.end(), text.begin(), text.end());
}

// SplitMix64 of (seed, frame): frame k's stream depends on nothing but the seed and k.
std::uint64_t frame_seed(std::uint64_t seed, std::uint64_t frame) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (frame + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

CameraServer::CameraServer(const world::Scenario& scenario, std::uint64_t seed)
    : scenario_(scenario), seed_(seed), finder_(scenario_) {}

CameraServer::~CameraServer() = default;

world::Renderer* CameraServer::renderer() {
  if (!renderer_tried_) {
    renderer_tried_ = true;
    try {
      renderer_ = std::make_unique<world::Renderer>(scenario_);
      for (int c = 1; c < renderer_->camera_count(); ++c) {
        if (renderer_->lens(c).image_size() != renderer_->lens(0).image_size()) {
          error_ = "scenario " + scenario_.name + ": cameras of different image sizes cannot be served as one image set";
          renderer_.reset();
          break;
        }
      }
      if (renderer_ && renderer_->camera_count() == 0) {
        error_ = "scenario " + scenario_.name + " has no cameras";
        renderer_.reset();
      }
    } catch (const world::ScenarioError& e) {
      error_ = e.what();
      renderer_.reset();
    }
  }
  return renderer_.get();
}

bool CameraServer::answer(char request, const world::Pose& pose, std::vector<std::uint8_t>& out) {
  switch (request) {
    case 'F':
      answer_vector(pose, out);
      return true;
    case 'I':
      answer_images(pose, out);
      return true;
    case 'C':
      answer_info(out);
      return true;
    default:
      return false;
  }
}

void CameraServer::answer_vector(const world::Pose& pose, std::vector<std::uint8_t>& out) {
  std::vector<float> v(static_cast<std::size_t>(finder_.size()));
  finder_.perceive(pose, v.data());
  put_u32(out, static_cast<std::uint32_t>(v.size()));
  for (const float f : v) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &f, sizeof bits);
    put_u32(out, bits);
  }
  ++vectors_;
}

void CameraServer::answer_images(const world::Pose& pose, std::vector<std::uint8_t>& out) {
  world::Renderer* r = renderer();
  if (r == nullptr) {
    for (int i = 0; i < 4; ++i) put_u32(out, 0);
    put_u64(out, images_);
    put_text(out, error_);
    return;
  }
  const cv::Size size = r->lens(0).image_size();
  const auto cameras = static_cast<std::uint32_t>(r->camera_count());
  put_u32(out, cameras);
  put_u32(out, static_cast<std::uint32_t>(size.width));
  put_u32(out, static_cast<std::uint32_t>(size.height));
  put_u32(out, kImageFormatBgr8);
  put_u64(out, images_);
  const std::size_t frame_bytes = static_cast<std::size_t>(size.width) * static_cast<std::size_t>(size.height) * 3;
  std::size_t at = out.size();
  out.resize(at + frame_bytes * cameras);
  world::Rng rng(frame_seed(seed_, images_));
  cv::Mat frame;
  for (std::uint32_t c = 0; c < cameras; ++c) {
    const world::Lighting light = world::draw_lighting(r->params(), rng);
    r->render(pose, static_cast<int>(c), light, rng, frame);
    // Copied row by row: a rendered frame need not be continuous.
    for (int y = 0; y < frame.rows; ++y) {
      std::memcpy(out.data() + at, frame.ptr<std::uint8_t>(y), static_cast<std::size_t>(frame.cols) * 3);
      at += static_cast<std::size_t>(frame.cols) * 3;
    }
  }
  ++images_;
}

void CameraServer::answer_info(std::vector<std::uint8_t>& out) {
  nlohmann::json j{{"scenario", scenario_.name}, {"protocol", kCameraProtocolVersion}};
  world::Renderer* r = renderer();
  if (r == nullptr) {
    j["error"] = error_;
    j["cameras"] = nlohmann::json::array();
  } else {
    for (int c = 0; c < r->camera_count(); ++c) {
      const world::LensModel& lens = r->lens(c);
      std::vector<double> k(9), d(5);
      for (int i = 0; i < 9; ++i) k[static_cast<std::size_t>(i)] = lens.camera_matrix()(i / 3, i % 3);
      for (int i = 0; i < 5; ++i) d[static_cast<std::size_t>(i)] = lens.distortion()[i];
      j["cameras"].push_back({{"width_px", lens.image_size().width},
                              {"height_px", lens.image_size().height},
                              {"heading_deg", scenario_.cameras[static_cast<std::size_t>(c)].heading_rad * 180.0 / std::numbers::pi},
                              {"camera_matrix", k},
                              {"distortion", d}});
    }
  }
  put_text(out, j.dump());
}

}  // namespace wmaze::sim
