// Progress on stderr: on a terminal a one-line bar with the rate and the time left, redrawn in place; otherwise
// (a log file, nohup, a batch scheduler) one plain line every 10 % or 30 s, e.g.
// "  sweep: trials 40/100, 3.1 trials/s, ETA 19 s". `--quiet` (set_quiet) turns both off.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace wmaze::app {

class ProgressBar {
 public:
  enum class Mode { automatic, terminal, lines, off };

  // Every bar of the process is silent after set_quiet(true) (the --quiet option).
  static void set_quiet(bool quiet) { quiet_flag().store(quiet); }
  [[nodiscard]] static bool quiet() { return quiet_flag().load(); }

  explicit ProgressBar(std::string label, std::string unit = "episodes", Mode mode = Mode::automatic)
      : label_(std::move(label)), unit_(std::move(unit)), mode_(resolve(mode)), start_(Clock::now()) {}
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  ~ProgressBar() { finish(); }

  void set_label(std::string label) { label_ = std::move(label); }
  // Restarts the clock of the rate (e.g. when a resumed run starts with units already done).
  void restart(std::int64_t done_before) {
    start_ = Clock::now();
    base_ = done_before;
  }
  // done of total units. `fraction` (0..1, optional) is a finer measure of the work done than done/total (e.g.
  // episodes inside running trials); the rate and the time left are computed from it.
  void update(std::int64_t done, std::int64_t total, double fraction = -1.0) {
    if (mode_ == Mode::off || total <= 0) return;
    if (fraction < 0.0) fraction = static_cast<double>(done) / static_cast<double>(total);
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double base_fraction = static_cast<double>(base_) / static_cast<double>(total);
    const double rate = elapsed > 0.0 ? (fraction - base_fraction) * static_cast<double>(total) / elapsed : 0.0;
    if (mode_ == Mode::terminal) {
      if (drawn_ && done < total && now - last_ < std::chrono::milliseconds(100)) return;
      last_ = now;
      drawn_ = true;
      constexpr int kWidth = 30;
      const int fill = static_cast<int>(fraction * kWidth);
      std::string bar(static_cast<std::size_t>(std::max(0, std::min(kWidth, fill))), '#');
      bar.resize(kWidth, '.');
      std::fprintf(stderr, "\r%s [%s] %3d%% %s\033[K", label_.c_str(), bar.c_str(), static_cast<int>(fraction * 100.0),
                   rate_text(done, total, fraction, rate, elapsed).c_str());
      std::fflush(stderr);
      return;
    }
    // Plain lines: at each 10 % step and at least every 30 s.
    const int decile = static_cast<int>(fraction * 10.0 + 1e-9);
    if (decile <= last_decile_ && now - last_ < std::chrono::seconds(30)) return;
    if (decile == 0 && now - last_ < std::chrono::seconds(30)) return;
    last_decile_ = std::max(last_decile_, decile);
    last_ = now;
    std::fprintf(stderr, "%s: %s %lld/%lld, %s\n", trimmed(label_).c_str(), unit_.c_str(),
                 static_cast<long long>(done), static_cast<long long>(total),
                 rate_text(done, total, fraction, rate, elapsed).c_str());
    std::fflush(stderr);
  }
  void finish() {
    if (mode_ == Mode::terminal && drawn_) {
      std::fprintf(stderr, "\r\033[K");
      std::fflush(stderr);
    }
    drawn_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;

  static std::atomic<bool>& quiet_flag() {
    static std::atomic<bool> flag{false};
    return flag;
  }
  static Mode resolve(Mode m) {
    if (quiet()) return Mode::off;
    if (m != Mode::automatic) return m;
    return isatty(STDERR_FILENO) != 0 ? Mode::terminal : Mode::lines;
  }
  static std::string trimmed(const std::string& s) {
    const auto first = s.find_first_not_of(' ');
    return first == std::string::npos ? s : s.substr(first);
  }
  std::string rate_text(std::int64_t done, std::int64_t total, double fraction, double rate, double elapsed) const {
    char buf[128];
    if (done >= total) {
      std::snprintf(buf, sizeof buf, "%.3g %s/s, done in %.0f s", rate, unit_.c_str(), elapsed);
    } else if (rate <= 0.0) {
      std::snprintf(buf, sizeof buf, "rate not known yet");
    } else {
      const double left = (1.0 - fraction) * static_cast<double>(total) / rate;
      std::snprintf(buf, sizeof buf, "%.3g %s/s, ETA %.0f s", rate, unit_.c_str(), left);
    }
    return buf;
  }

  std::string label_;
  std::string unit_;
  Mode mode_;
  Clock::time_point start_;
  std::int64_t base_ = 0;
  bool drawn_ = false;
  int last_decile_ = 0;
  Clock::time_point last_{};
};

}  // namespace wmaze::app
