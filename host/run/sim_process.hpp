// app::SimProcess: wmaze-sim as a child process (for `wmaze sim-run` and `wmaze bench sil`): start, read its status,
// stop it.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wmaze::app {

class SimProcess {
 public:
  // Starts `program` with --link-dir and --status in a fresh temporary directory plus `args`, and waits
  // (at most `timeout`) for the status file. Throws std::runtime_error when it does not come up.
  // The child dies with this process however it ends, and the temporary directory goes with them:
  //  - SIGKILL (or any death) of this process: the child's parent-death signal is SIGTERM, and wmaze-sim removes
  //    the directory it was told it owns (--own-link-dir) on its way out;
  //  - SIGINT/SIGTERM/SIGHUP of this process: its handler stops and reaps the child first, then dies of the signal,
  //    so whoever waits for this process finds both gone;
  //  - a normal exit or an exception: the destructor.
  // Construct it on the thread that lives as long as the run: the parent-death signal follows the creating thread.
  SimProcess(const std::filesystem::path& program, const std::vector<std::string>& args,
             std::chrono::milliseconds timeout = std::chrono::milliseconds(10000));
  SimProcess(const SimProcess&) = delete;
  SimProcess& operator=(const SimProcess&) = delete;
  ~SimProcess();

  [[nodiscard]] const nlohmann::json& status() const { return status_; }
  [[nodiscard]] std::string pioneer() const { return status_.at("pioneer_link").get<std::string>(); }
  [[nodiscard]] std::string ir() const { return status_.at("ir_link").get<std::string>(); }
  [[nodiscard]] std::string camera() const { return status_.at("camera").get<std::string>(); }
  [[nodiscard]] std::string control_socket() const { return status_.at("control").get<std::string>(); }
  // One control line (e.g. "stat"); the simulator's reply line.
  [[nodiscard]] std::string control(const std::string& line) const;
  // SIGTERM, then wait; returns the exit status (also done by the destructor).
  int stop();

 private:
  [[noreturn]] void fail(const std::string& message);

  pid_t pid_ = -1;
  std::size_t slot_ = 0;  // where the signal handler finds pid_
  std::filesystem::path dir_;
  nlohmann::json status_;
};

// wmaze-sim next to the running program (build/bin/), unless `override_path` is given.
[[nodiscard]] std::filesystem::path sim_program(const std::string& override_path = {});

}  // namespace wmaze::app
