// The page's files (tools/view/page/), embedded in the program by the build (tools/cmake/embed_files.cmake).
#pragma once

#include <span>
#include <string_view>

namespace wmaze::view {

struct Asset {
  std::string_view path;  // as requested: "/index.html"
  std::string_view content_type;
  std::string_view bytes;
};

[[nodiscard]] std::span<const Asset> page_assets();

}  // namespace wmaze::view
