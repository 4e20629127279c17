// The loader of the codecs plugin: opened once, at the first call that needs it.
#include "codecs.hpp"

#include <dlfcn.h>

#include <mutex>
#include <system_error>

#include "plugin_table.hpp"

namespace wmaze::codecs {

namespace fs = std::filesystem;

fs::path plugin_path() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "lib/wmaze/libwmaze_codecs.so";
  return exe.parent_path().parent_path() / "lib" / "wmaze" / "libwmaze_codecs.so";
}

namespace {

const PluginTable& table() {
  static const PluginTable* loaded = nullptr;
  static std::string failure;
  static std::once_flag once;
  std::call_once(once, [] {
    const fs::path path = plugin_path();
    void* lib = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (lib == nullptr) {
      const char* why = ::dlerror();
      failure = "the image codecs plugin " + path.string() + " cannot be opened (" + (why ? why : "unknown") +
                "); it is built with the programs (cmake --build build)";
      return;
    }
    const auto get = reinterpret_cast<const PluginTable* (*)()>(::dlsym(lib, "wmaze_codecs_table"));
    const PluginTable* t = get ? get() : nullptr;
    if (t == nullptr || t->version != kPluginVersion) {
      failure = "the image codecs plugin " + path.string() + " is not this build's (rebuild: cmake --build build)";
      return;
    }
    loaded = t;  // the library stays open until the process ends
  });
  if (loaded == nullptr) throw CodecsMissing(failure);
  return *loaded;
}

}  // namespace

cv::Mat imread(const std::string& file, int flags) { return table().imread(file, flags); }

bool imwrite(const std::string& file, const cv::Mat& image, const std::vector<int>& params) {
  return table().imwrite(file, image, params);
}

bool imencode(const std::string& ext, const cv::Mat& image, std::vector<std::uint8_t>& out, const std::vector<int>& params) {
  return table().imencode(ext, image, out, params);
}

VideoReader::~VideoReader() {
  if (handle_ != nullptr) table().video_close(handle_);
}

bool VideoReader::open(const std::string& file) {
  if (handle_ != nullptr) {
    table().video_close(handle_);
    handle_ = nullptr;
  }
  handle_ = table().video_open(file);
  return handle_ != nullptr;
}

bool VideoReader::read(cv::Mat& frame) { return handle_ != nullptr && table().video_read(handle_, frame); }

}  // namespace wmaze::codecs
