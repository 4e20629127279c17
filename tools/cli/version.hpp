// The version every program prints for --version: the project's version and the git describe of the build.
#pragma once

#include <string>

namespace wmaze::cli {

// "wmaze-sim 0.1.0 (git 4102310-dirty)".
[[nodiscard]] std::string version_line(const std::string& program);

}  // namespace wmaze::cli
