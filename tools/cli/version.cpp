// The version line: the project version from CMake, the describe from the header generated at build time.
#include "cli/version.hpp"

#include "wmaze_describe.hpp"

namespace wmaze::cli {

std::string version_line(const std::string& program) {
  return program + " " + WMAZE_PROJECT_VERSION + " (git " + WMAZE_DESCRIBE + ")";
}

}  // namespace wmaze::cli
