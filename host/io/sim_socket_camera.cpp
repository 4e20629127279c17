// SimImageLink: 'C' once for the lens models, 'I' per image set; SimSocketCamera hands out one camera of it.
#include "sim_socket_camera.hpp"

#include <asio/io_context.hpp>
#include <nlohmann/json.hpp>

#include "io/serial_port.hpp"
#include "io/sim_camera.hpp"

namespace wmaze::io {

struct SimImageLink::Impl {
  asio::io_context io;
  SimCamera camera{io};
};

SimImageLink::SimImageLink(const std::string& spec) : impl_(std::make_unique<Impl>()) {
  if (!is_sim_camera_spec(spec)) throw CameraError("camera " + spec + ": not a simulator camera (want sim:PATH)");
  path_ = spec.substr(spec.find(':') + 1);
  std::string info;
  try {
    impl_->camera.connect(spec);
    info = impl_->camera.camera_info();
  } catch (const IoError& e) {
    throw CameraError(std::string(e.what()) + " (is wmaze-sim running? its status line names the camera endpoint)");
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(info);
    scenario_ = j.at("scenario").get<std::string>();
    if (j.contains("error")) throw CameraError("camera " + path_ + ": the simulator renders no images: " + j.at("error").get<std::string>());
    for (const auto& c : j.at("cameras")) {
      SimCameraModel m;
      m.image_size = {c.at("width_px").get<int>(), c.at("height_px").get<int>()};
      m.heading_deg = c.at("heading_deg").get<double>();
      const auto k = c.at("camera_matrix").get<std::vector<double>>();
      const auto d = c.at("distortion").get<std::vector<double>>();
      if (k.size() != 9 || d.size() != 5) throw CameraError("camera " + path_ + ": a lens model without 9 + 5 numbers");
      for (int i = 0; i < 9; ++i) m.camera_matrix(i / 3, i % 3) = k[static_cast<std::size_t>(i)];
      for (int i = 0; i < 5; ++i) m.distortion[i] = d[static_cast<std::size_t>(i)];
      cameras_.push_back(m);
    }
  } catch (const nlohmann::json::exception& e) {
    throw CameraError("camera " + path_ + ": camera info is not what wmaze-sim sends: " + e.what());
  }
  if (cameras_.empty()) throw CameraError("camera " + path_ + ": the simulator has no cameras");
  taken_.assign(cameras_.size(), true);
}

SimImageLink::~SimImageLink() = default;

std::uint64_t SimImageLink::fetch(std::vector<cv::Mat>& frames) {
  SimImages s;
  try {
    s = impl_->camera.images();
  } catch (const IoError& e) {
    throw CameraError(e.what());
  }
  if (s.cameras != cameras_.size()) {
    throw CameraError("camera " + path_ + ": " + std::to_string(s.cameras) + " images, but " + std::to_string(cameras_.size()) + " cameras");
  }
  frames.resize(s.cameras);
  for (std::uint32_t c = 0; c < s.cameras; ++c) {
    const cv::Mat view(static_cast<int>(s.height), static_cast<int>(s.width), CV_8UC3, const_cast<std::uint8_t*>(s.camera(c)));
    view.copyTo(frames[c]);
  }
  ++sets_;
  return s.frame;
}

void SimImageLink::frame_of(int camera, cv::Mat& out) {
  const auto c = static_cast<std::size_t>(camera);
  if (c >= cameras_.size()) throw CameraError("camera " + path_ + ": no camera " + std::to_string(camera));
  if (taken_[c]) {
    fetch(latest_);
    taken_.assign(cameras_.size(), false);
  }
  taken_[c] = true;
  latest_[c].copyTo(out);
}

SimSocketCamera::SimSocketCamera(std::shared_ptr<SimImageLink> link, int camera) : link_(std::move(link)), camera_(camera) {
  if (camera_ < 0 || camera_ >= static_cast<int>(link_->cameras().size())) {
    throw CameraError("camera " + link_->path() + ": the simulator has " + std::to_string(link_->cameras().size()) + " camera(s), not " +
                      std::to_string(camera_ + 1));
  }
}

bool SimSocketCamera::do_grab(cv::Mat& bgr) {
  link_->frame_of(camera_, bgr);
  return true;
}

std::string SimSocketCamera::do_describe() const {
  return "wmaze-sim camera " + std::to_string(camera_) + " (" + link_->scenario() + ") at " + link_->path();
}

}  // namespace wmaze::io
