// bench_journal: what journaling costs a sweep. The `wmaze sweep` command itself (6 cells x N trials of 100
// training + 2 x 100 evaluation episodes, the thesis' sizes; a few seconds) runs with its journal and with
// --no-journal, alternately in one run so that both see the same load, several times; the medians and the median
// of the paired ratios are compared, with the load average. A program, not a ctest test (docs/performance.md §3).
//   build/bin/bench_journal [--repetitions N] [--trials N] [--threads T] [--sync-interval S] [--program WMAZE]
//                           [--also OTHER_WMAZE]
// --also adds a third side: another build of wmaze (e.g. the previous one) with its journal, in the same rounds.
#include <sys/resource.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double load_average() {
  double l[1] = {0.0};
  return ::getloadavg(l, 1) == 1 ? l[0] : 0.0;
}

struct Time {
  double wall = 0.0;
  double cpu = 0.0;  // user + system of the process and its threads: less at the mercy of the machine's load
};

// Runs args (stdout and stderr to /dev/null); exits the benchmark when the command fails.
Time run(const std::vector<std::string>& args) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  rusage u{};
  ::wait4(pid, &status, 0, &u);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string line;
    for (const std::string& a : args) line += " " + a;
    std::fprintf(stderr, "bench_journal: failed (status %d):%s\n", status, line.c_str());
    std::exit(1);
  }
  const double cpu = static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
                     1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  return {wall, cpu};
}

struct Side {
  std::string name;
  std::string program;
  bool journal = true;
  std::vector<double> wall;
  std::vector<double> cpu;
};

}  // namespace

int main(int argc, char** argv) {
  int repetitions = 8;
  int trials = 100;
  std::string threads = "0";
  std::string sync_interval;
  std::string program = WMAZE_PROGRAM;
  std::string also;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const std::string v = argv[i + 1];
    if (a == "--repetitions") repetitions = std::max(1, std::atoi(v.c_str()));
    else if (a == "--trials") trials = std::max(1, std::atoi(v.c_str()));
    else if (a == "--threads") threads = v;
    else if (a == "--sync-interval") sync_interval = v;
    else if (a == "--program") program = v;
    else if (a == "--also") also = v;
    else {
      std::fprintf(stderr, "usage: bench_journal [--repetitions N] [--trials N] [--threads T] [--sync-interval S] "
                           "[--program WMAZE] [--also OTHER_WMAZE]\n");
      return 2;
    }
  }
  if (argc % 2 == 0) {
    std::fprintf(stderr, "bench_journal: %s needs a value\n", argv[argc - 1]);
    return 2;
  }
  const fs::path base = fs::temp_directory_path() / ("wmaze-bench-journal-" + std::to_string(::getpid()));
  fs::create_directories(base);
  const auto sweep = [&](const Side& s, const fs::path& out) {
    std::vector<std::string> args = {s.program, "sweep", "--grid", "lambda=0.7,0.83,0.95", "--grid", "alpha=0.01,0.1",
                                     "--trials", std::to_string(trials), "--threads", threads, "--quiet",
                                     "--cache-dir", (base / "cache").string(), "--out", out.string()};
    if (!s.journal) args.emplace_back("--no-journal");
    if (s.journal && !sync_interval.empty() && s.program == program) {
      args.emplace_back("--sync-interval");
      args.push_back(sync_interval);
    }
    fs::remove_all(out);
    return run(args);
  };
  std::vector<Side> sides = {{"with the journal", program, true, {}, {}},
                             {"without (--no-journal)", program, false, {}, {}}};
  if (!also.empty()) sides.push_back({"--also, with its journal", also, true, {}, {}});
  const double load_before = load_average();
  static_cast<void>(sweep(sides[0], base / "warm-up"));  // the SOM into the cache, the program into the page cache
  if (!also.empty()) static_cast<void>(sweep(sides[2], base / "warm-up-also"));
  std::vector<double> ratios;  // with / without, per round (the two runs of a round are adjacent)
  std::vector<double> ratios_also;
  for (int r = 0; r < repetitions; ++r) {
    // Rotated order round by round (ABBA for two sides): a drift of the load over a round cancels out.
    std::vector<std::size_t> order(sides.size());
    for (std::size_t k = 0; k < sides.size(); ++k) order[k] = (k + static_cast<std::size_t>(r)) % sides.size();
    if (sides.size() == 2 && r % 2 == 1) std::swap(order[0], order[1]);
    for (const std::size_t k : order) {
      const Time t = sweep(sides[k], base / ("run" + std::to_string(k)));
      sides[k].wall.push_back(t.wall);
      sides[k].cpu.push_back(t.cpu);
    }
    ratios.push_back(sides[0].wall.back() / sides[1].wall.back());
    if (!also.empty()) ratios_also.push_back(sides[2].wall.back() / sides[1].wall.back());
  }
  fs::remove_all(base);
  std::printf("wmaze sweep of 6 cells x %d trials (100 training + 2 x 100 evaluation episodes), --threads %s, %d "
              "repetitions per side, alternating; load average %.2f before, %.2f after:\n",
              trials, threads.c_str(), repetitions, load_before, load_average());
  for (const Side& s : sides) {
    std::printf("  %-26s wall median %.3f s (min %.3f, max %.3f), CPU median %.3f s\n", s.name.c_str(),
                median(s.wall), *std::min_element(s.wall.begin(), s.wall.end()),
                *std::max_element(s.wall.begin(), s.wall.end()), median(s.cpu));
  }
  const auto report = [&](const Side& s, const std::vector<double>& r) {
    // The fastest run of a side is the one the other load slowed least: the ratio of the minima is the third view.
    const double min_ratio = *std::min_element(s.wall.begin(), s.wall.end()) /
                             *std::min_element(sides[1].wall.begin(), sides[1].wall.end());
    std::printf("  %s: %+.2f %% of the sweep's wall time (median of the paired ratios; medians %+.2f %%, minima "
                "%+.2f %%), %+.2f %% of its CPU time\n",
                s.name.c_str(), 100.0 * (median(r) - 1.0), 100.0 * (median(s.wall) / median(sides[1].wall) - 1.0),
                100.0 * (min_ratio - 1.0), 100.0 * (median(s.cpu) / median(sides[1].cpu) - 1.0));
  };
  report(sides[0], ratios);
  if (!also.empty()) report(sides[2], ratios_also);
  return 0;
}
