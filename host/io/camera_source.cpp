// The checks every frame passes, and --camera parsing.
#include "camera_source.hpp"

#include "dc1394_camera.hpp"
#include "file_camera.hpp"

#include <cctype>

namespace wmaze::io {

bool CameraSource::grab(cv::Mat& bgr) {
  if (!do_grab(bgr)) return false;
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw CameraError(do_describe() + ": frame " + std::to_string(frames_) + " is not a 3-channel 8-bit colour image");
  }
  ++frames_;
  return true;
}

CameraSpec parse_camera_spec(const std::string& text) {
  const std::string usage = "--camera: \"" + text + "\": expected dc1394[:GUID|:INDEX], files:DIR, files:VIDEO or sim:ENDPOINT";
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string arg = colon == std::string::npos ? std::string() : text.substr(colon + 1);
  CameraSpec s;
  s.argument = arg;
  if (kind == "dc1394") {
    s.kind = CameraSpec::Kind::kDc1394;
    const std::string digits = arg.rfind("0x", 0) == 0 ? arg.substr(2) : arg;
    for (char c : digits) {
      if (!std::isxdigit(static_cast<unsigned char>(c))) throw CameraError(usage + " (a GUID is hexadecimal)");
    }
    if (digits.size() > 16) throw CameraError(usage + " (a GUID has at most 16 hex digits)");
  } else if (kind == "files") {
    s.kind = CameraSpec::Kind::kFiles;
    if (arg.empty()) throw CameraError(usage + " (files: needs a folder or a video file)");
  } else if (kind == "sim") {
    s.kind = CameraSpec::Kind::kSim;
    if (arg.empty()) throw CameraError(usage + " (sim: needs an endpoint, e.g. sim:local)");
  } else {
    throw CameraError(usage);
  }
  return s;
}

std::unique_ptr<CameraSource> open_camera(const CameraSpec& spec) {
  switch (spec.kind) {
    case CameraSpec::Kind::kDc1394: return std::make_unique<Dc1394Camera>(spec.argument);
    case CameraSpec::Kind::kFiles: return std::make_unique<FileCamera>(spec.argument);
    case CameraSpec::Kind::kSim: return nullptr;
  }
  return nullptr;
}

}  // namespace wmaze::io
