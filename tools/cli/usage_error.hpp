// A bad command-line value (not a data file's): every program reports it with exit code 2.
#pragma once

#include <stdexcept>

namespace wmaze::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wmaze::cli
