// Runs a shell command line for the program tests: what it printed (as the command redirects it) and its exit code.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace wmaze::test {

struct Ran {
  int code = -1;  // -1 when the command could not run or died of a signal
  std::string output;
};

inline Ran run_command(const std::string& command) {
  Ran r;
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p) != nullptr) r.output += buf;
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace wmaze::test
