// Image files through OpenCV, with the size read first from the PNG or JPEG header (so a huge image is refused
// before it is decoded) and stderr held while OpenCV and libpng run, so their messages go into ours.
#include "io/image_file.hpp"

#include <jpeglib.h>
#include <png.h>
#include <unistd.h>

#include <csetjmp>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>  // the flags; the codecs come from the plugin

#include "codecs/codecs.hpp"
#include <optional>

namespace wmaze::io {

namespace fs = std::filesystem;

namespace {

std::optional<cv::Size> png_size(const std::string& file) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, file.c_str()) == 0) return std::nullopt;  // not a PNG (or broken)
  const cv::Size size(static_cast<int>(std::min<png_uint_32>(image.width, 1u << 30)),
                      static_cast<int>(std::min<png_uint_32>(image.height, 1u << 30)));
  png_image_free(&image);
  return size;
}

struct JpegErrors {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
};

std::optional<cv::Size> jpeg_size(const std::string& file) {
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (f == nullptr) return std::nullopt;
  std::optional<cv::Size> size;
  jpeg_decompress_struct info{};
  JpegErrors errors{};
  info.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = [](j_common_ptr c) { std::longjmp(reinterpret_cast<JpegErrors*>(c->err)->jump, 1); };
  errors.manager.output_message = [](j_common_ptr) {};
  if (setjmp(errors.jump) == 0) {
    jpeg_create_decompress(&info);
    jpeg_stdio_src(&info, f);
    if (jpeg_read_header(&info, TRUE) == JPEG_HEADER_OK) {
      size = cv::Size(static_cast<int>(info.image_width), static_cast<int>(info.image_height));
    }
  }
  jpeg_destroy_decompress(&info);
  std::fclose(f);
  return size;
}

bool starts_with_bytes(const std::string& file, std::initializer_list<unsigned char> magic) {
  std::ifstream in(file, std::ios::binary);
  for (unsigned char m : magic) {
    if (in.get() != m) return false;
  }
  return true;
}

// Holds fd 2 in a temporary file while decoders run (OpenCV's logger and libpng's default handlers print there).
class HeldStderr {
 public:
  HeldStderr() : file_(std::tmpfile()) {
    std::fflush(stderr);
    if (file_ != nullptr) saved_ = ::dup(STDERR_FILENO);
    if (saved_ >= 0 && ::dup2(::fileno(file_), STDERR_FILENO) < 0) {
      ::close(saved_);
      saved_ = -1;
    }
  }
  HeldStderr(const HeldStderr&) = delete;
  HeldStderr& operator=(const HeldStderr&) = delete;
  ~HeldStderr() { release(); }

  // Gives fd 2 back; returns what was written meanwhile.
  std::string release() {
    std::string said;
    if (saved_ >= 0) {
      std::fflush(stderr);
      ::dup2(saved_, STDERR_FILENO);
      ::close(saved_);
      saved_ = -1;
      std::rewind(file_);
      for (int c = std::fgetc(file_); c != EOF; c = std::fgetc(file_)) said += static_cast<char>(c);
    }
    if (file_ != nullptr) {
      std::fclose(file_);
      file_ = nullptr;
    }
    return said;
  }

 private:
  std::FILE* file_;
  int saved_ = -1;
};

// libpng's own words ("libpng error: Read Error"), without OpenCV's log lines around them.
std::string libpng_says(const std::string& held) {
  std::string out;
  std::size_t pos = 0;
  while (pos < held.size()) {
    std::size_t end = held.find('\n', pos);
    if (end == std::string::npos) end = held.size();
    const std::string line = held.substr(pos, end - pos);
    if (line.rfind("libpng", 0) == 0) out += (out.empty() ? "" : "; ") + line;
    pos = end + 1;
  }
  return out;
}

}  // namespace

cv::Mat read_image(const fs::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw ImageError(file + ": no such image file");
  std::optional<cv::Size> header;
  if (starts_with_bytes(file, {0x89, 'P', 'N', 'G'})) header = png_size(file);
  else if (starts_with_bytes(file, {0xFF, 0xD8})) header = jpeg_size(file);
  if (header) {
    if (const std::string p = image_size_problem(header->width, header->height); !p.empty()) {
      throw ImageError(file + ": " + p + " (nothing decoded)");
    }
  }
  cv::Mat image;
  std::string failure;
  HeldStderr held;
  try {
    image = codecs::imread(file, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    failure = "its decoder failed";  // OpenCV's own text names its source files, not the problem
  }
  const std::string said = libpng_says(held.release());  // warnings of an image that was read are dropped
  if (image.empty()) {
    if (failure.empty()) failure = said;
    throw ImageError(file + ": cannot be read as an image (PNG, JPEG, BMP, PPM, TIFF...)" +
                     (failure.empty() ? "" : ": " + failure));
  }
  if (const std::string p = image_size_problem(image.cols, image.rows); !p.empty()) throw ImageError(file + ": " + p);
  return image;
}

}  // namespace wmaze::io
