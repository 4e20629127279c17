// Whether a process is still alive, read from /proc (a zombie counts as exited): for the process-lifetime tests.
#pragma once

#include <sys/types.h>

#include <fstream>
#include <string>

namespace wmaze::test {

inline bool process_running(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("State:", 0) == 0) return line.find('Z') == std::string::npos;
  }
  return false;  // gone
}

}  // namespace wmaze::test
