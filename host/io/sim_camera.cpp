// io::SimCamera: one request byte, one counted float vector back, synchronously.
#include "io/sim_camera.hpp"

#include <array>
#include <cstring>

#include <asio/read.hpp>
#include <asio/write.hpp>

#include "io/serial_port.hpp"

namespace wmaze::io {

namespace {
constexpr std::uint32_t kMaxValues = 4096;
constexpr std::uint32_t kMaxCameras = 16;
constexpr std::uint32_t kMaxSide = 8192;
constexpr std::uint32_t kMaxText = 1U << 20;

std::string socket_path(const std::string& spec) {
  for (const char* prefix : {"sim:", "unix:"}) {
    const std::size_t n = std::strlen(prefix);
    if (spec.compare(0, n, prefix) == 0) return spec.substr(n);
  }
  return {};
}
}  // namespace

bool is_sim_camera_spec(const std::string& spec) { return !socket_path(spec).empty(); }

void SimCamera::connect(const std::string& spec) {
  path_ = socket_path(spec);
  if (path_.empty()) throw IoError("camera " + spec + ": not a simulator camera (want sim:PATH or unix:PATH)");
  std::error_code ec;
  socket_.connect(asio::local::stream_protocol::endpoint(path_), ec);
  if (ec) throw IoError("camera " + path_ + ": cannot connect: " + ec.message());
}

std::vector<float> SimCamera::frame() {
  std::error_code ec;
  const std::array<std::uint8_t, 1> request{'F'};
  asio::write(socket_, asio::buffer(request), ec);
  std::array<std::uint8_t, 4> head{};
  if (!ec) asio::read(socket_, asio::buffer(head), ec);
  if (ec) throw IoError("camera " + path_ + ": " + ec.message());
  const std::uint32_t n = static_cast<std::uint32_t>(head[0]) | static_cast<std::uint32_t>(head[1]) << 8 |
                          static_cast<std::uint32_t>(head[2]) << 16 | static_cast<std::uint32_t>(head[3]) << 24;
  if (n > kMaxValues) throw IoError("camera " + path_ + ": frame of " + std::to_string(n) + " values");
  std::vector<std::uint8_t> raw(std::size_t{n} * 4);
  asio::read(socket_, asio::buffer(raw), ec);
  if (ec) throw IoError("camera " + path_ + ": " + ec.message());
  std::vector<float> out(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t bits = static_cast<std::uint32_t>(raw[4 * i]) | static_cast<std::uint32_t>(raw[4 * i + 1]) << 8 |
                               static_cast<std::uint32_t>(raw[4 * i + 2]) << 16 |
                               static_cast<std::uint32_t>(raw[4 * i + 3]) << 24;
    std::memcpy(&out[i], &bits, sizeof bits);
  }
  ++frames_;
  return out;
}

void SimCamera::request(char what) {
  std::error_code ec;
  const std::array<std::uint8_t, 1> byte{static_cast<std::uint8_t>(what)};
  asio::write(socket_, asio::buffer(byte), ec);
  if (ec) throw IoError("camera " + path_ + ": " + ec.message());
}

std::uint32_t SimCamera::read_u32() {
  std::error_code ec;
  std::array<std::uint8_t, 4> b{};
  asio::read(socket_, asio::buffer(b), ec);
  if (ec) throw IoError("camera " + path_ + ": " + ec.message());
  return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 | static_cast<std::uint32_t>(b[2]) << 16 |
         static_cast<std::uint32_t>(b[3]) << 24;
}

SimImages SimCamera::images() {
  request('I');
  SimImages s;
  s.cameras = read_u32();
  s.width = read_u32();
  s.height = read_u32();
  s.format = read_u32();
  const std::uint32_t lo = read_u32();
  const std::uint32_t hi = read_u32();
  s.frame = static_cast<std::uint64_t>(hi) << 32 | lo;
  std::error_code ec;
  if (s.cameras == 0) {  // the simulator cannot render: a message instead of images
    const std::uint32_t n = read_u32();
    if (n > kMaxText) throw IoError("camera " + path_ + ": no images, and a message of " + std::to_string(n) + " bytes");
    std::string text(n, '\0');
    asio::read(socket_, asio::buffer(text), ec);
    if (ec) throw IoError("camera " + path_ + ": " + ec.message());
    throw IoError("camera " + path_ + ": the simulator renders no images: " + text);
  }
  if (s.cameras > kMaxCameras || s.width == 0 || s.height == 0 || s.width > kMaxSide || s.height > kMaxSide || s.format != 1) {
    throw IoError("camera " + path_ + ": bad image header (" + std::to_string(s.cameras) + " cameras, " + std::to_string(s.width) +
                  " x " + std::to_string(s.height) + ", format " + std::to_string(s.format) + ")");
  }
  s.pixels.resize(std::size_t{s.cameras} * s.width * s.height * 3);
  asio::read(socket_, asio::buffer(s.pixels), ec);
  if (ec) throw IoError("camera " + path_ + ": " + ec.message());
  ++frames_;
  return s;
}

std::string SimCamera::camera_info() {
  request('C');
  const std::uint32_t n = read_u32();
  if (n > kMaxText) throw IoError("camera " + path_ + ": camera info of " + std::to_string(n) + " bytes");
  std::string text(n, '\0');
  std::error_code ec;
  asio::read(socket_, asio::buffer(text), ec);
  if (ec) throw IoError("camera " + path_ + ": " + ec.message());
  return text;
}

}  // namespace wmaze::io
