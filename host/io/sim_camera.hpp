// io::SimCamera: perceptual frames from wmaze-sim's camera socket (a Unix stream socket, see docs/sil.md).
//
// Wire format (little-endian; sim/devices/camera_server.hpp, docs/sil.md): the client sends one byte per answer
// wanted. 'F': u32 n and n float32 values, the blob-finder panel heights of all its cameras at the robot's true
// pose. 'I': every camera's rendered image at the true pose (a 24-byte header: u32 cameras, width, height,
// format (1 = BGR8), u64 frame index; then the pixels). 'C': u32 length and a JSON text with each camera's
// lens model.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <asio/io_context.hpp>
#include <asio/local/stream_protocol.hpp>

namespace wmaze::io {

// One set of rendered images, as the simulator sent it.
struct SimImages {
  std::uint32_t cameras = 0;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t format = 0;  // 1: 8-bit BGR, rows top to bottom, no padding
  std::uint64_t frame = 0;   // the simulator's frame index (its lighting and noise depend on it and the seed)
  std::vector<std::uint8_t> pixels;  // cameras x height x width x 3

  [[nodiscard]] const std::uint8_t* camera(std::uint32_t c) const {
    return pixels.data() + std::size_t{c} * width * height * 3;
  }
};

class SimCamera {
 public:
  explicit SimCamera(asio::io_context& io) : socket_(io) {}
  // spec: "sim:PATH" or "unix:PATH" (the camera endpoint in wmaze-sim's status). Throws IoError.
  void connect(const std::string& spec);
  // One frame; throws IoError when the simulator is gone or answers nonsense.
  std::vector<float> frame();
  // One set of rendered images ('I'); throws IoError when the simulator cannot render its scenario or is gone.
  SimImages images();
  // The cameras' lens models ('C'), the JSON text as sent.
  std::string camera_info();
  [[nodiscard]] std::uint64_t frames() const { return frames_; }

 private:
  asio::local::stream_protocol::socket socket_;
  std::string path_;
  std::uint32_t read_u32();
  void request(char what);

  std::uint64_t frames_ = 0;
};

// Whether a --camera SPEC names the simulator's socket.
[[nodiscard]] bool is_sim_camera_spec(const std::string& spec);

}  // namespace wmaze::io
