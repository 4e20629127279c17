// app::SimProcess: fork with a parent-death signal, poll for the status file, SIGTERM and waitpid at the end, and the
// signal handler that takes the children down with this process.
#include "run/sim_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace wmaze::app {

namespace fs = std::filesystem;

namespace {

// A signal handler reaches only static storage: the live children are the one process-wide table here.
constexpr std::size_t kMaxChildren = 8;
constexpr std::array<int, 3> kStopSignals{SIGINT, SIGTERM, SIGHUP};
std::array<std::atomic<pid_t>, kMaxChildren> g_children{};  // 0: no child in the slot
static_assert(std::atomic<pid_t>::is_always_lock_free);

// Slots and handlers are taken and given back under the mutex (never touched by the handler).
std::mutex g_mutex;
std::array<bool, kMaxChildren> g_slot_used{};
int g_live = 0;
std::array<struct sigaction, kStopSignals.size()> g_previous{};
std::array<bool, kStopSignals.size()> g_installed{};

void wait_for(pid_t pid, int* status) {
  while (::waitpid(pid, status, 0) < 0 && errno == EINTR) {
  }
}

// SIGINT/SIGTERM/SIGHUP: stop and reap every child (each removes the directory it owns), then die of the signal as
// before, so the caller's `wait` finds everything gone. Only async-signal-safe calls.
extern "C" void on_stop_signal_with_children(int sig) {
  const int saved_errno = errno;
  std::array<pid_t, kMaxChildren> pids{};
  for (std::size_t i = 0; i < kMaxChildren; ++i) {
    pids[i] = g_children[i].exchange(0);
    if (pids[i] > 0) ::kill(pids[i], SIGTERM);
  }
  for (const pid_t pid : pids) {
    if (pid > 0) wait_for(pid, nullptr);
  }
  for (std::size_t i = 0; i < kStopSignals.size(); ++i) {
    if (kStopSignals[i] == sig) ::sigaction(sig, &g_previous[i], nullptr);
  }
  ::raise(sig);  // to the disposition this process had before (at once: SA_NODEFER)
  errno = saved_errno;
}

std::size_t take_slot() {
  const std::lock_guard lock(g_mutex);
  std::size_t slot = 0;
  while (slot < kMaxChildren && g_slot_used[slot]) ++slot;
  if (slot == kMaxChildren) throw std::runtime_error("wmaze-sim: more than " + std::to_string(kMaxChildren) + " at once");
  g_slot_used[slot] = true;
  if (g_live++ == 0) {
    for (std::size_t i = 0; i < kStopSignals.size(); ++i) {
      struct sigaction now {};
      now.sa_handler = on_stop_signal_with_children;
      sigemptyset(&now.sa_mask);
      // A second signal while the handler waits ends this process at once (the child follows by its death signal).
      now.sa_flags = SA_RESETHAND | SA_NODEFER;
      ::sigaction(kStopSignals[i], nullptr, &g_previous[i]);
      // An ignored signal stays ignored (nohup): it does not end this process, so it must not end the child.
      g_installed[i] = g_previous[i].sa_handler != SIG_IGN;
      if (g_installed[i]) ::sigaction(kStopSignals[i], &now, nullptr);
    }
  }
  return slot;
}

void give_back_slot(std::size_t slot) {
  const std::lock_guard lock(g_mutex);
  g_slot_used[slot] = false;
  if (--g_live == 0) {
    for (std::size_t i = 0; i < kStopSignals.size(); ++i) {
      if (g_installed[i]) ::sigaction(kStopSignals[i], &g_previous[i], nullptr);
    }
  }
}

sigset_t stop_signal_set() {
  sigset_t set;
  sigemptyset(&set);
  for (const int s : kStopSignals) sigaddset(&set, s);
  return set;
}

// Between fork and exec only async-signal-safe calls: this process may have other threads.
[[noreturn]] void exec_child(pid_t parent, const char* dir, char* const* argv, int error_fd) {
  // SIGTERM (not SIGKILL) so that wmaze-sim ends as on `stop()`: its QEMUs reaped, its link directory removed.
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) {  // the parent died before prctl: no signal will come
    ::rmdir(dir);               // still empty
    ::_exit(127);
  }
  // The child's status line on stdout is not ours to print; its errors on stderr are.
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, STDOUT_FILENO);
  // The stop signals stay blocked through exec: one that comes before wmaze-sim's handlers are in waits for them.
  ::execve(argv[0], argv, environ);
  const int e = errno;
  [[maybe_unused]] const ssize_t n = ::write(error_fd, &e, sizeof e);
  ::_exit(127);
}

}  // namespace

fs::path sim_program(const std::string& override_path) {
  if (!override_path.empty()) return override_path;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) return self.parent_path() / "wmaze-sim";
  return "wmaze-sim";
}

SimProcess::SimProcess(const fs::path& program, const std::vector<std::string>& args,
                       std::chrono::milliseconds timeout) {
  std::string tmpl = (fs::temp_directory_path() / "wmaze-sim-run-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp: " + std::string(std::strerror(errno)));
  dir_ = tmpl;
  const fs::path status_file = dir_ / "status.json";
  std::vector<std::string> argv_s{program.string(), "--link-dir", dir_.string(), "--own-link-dir", "--status",
                                  status_file.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  try {
    slot_ = take_slot();
  } catch (const std::runtime_error&) {
    std::error_code ec;
    fs::remove(dir_, ec);
    throw;
  }

  std::array<int, 2> exec_error{};  // close-on-exec: EOF says the exec worked, an int says why it did not
  if (::pipe2(exec_error.data(), O_CLOEXEC) != 0) fail("pipe: " + std::string(std::strerror(errno)));
  // Blocked across fork, so that a stop signal cannot find the child running before its slot is filled.
  const sigset_t stops = stop_signal_set();
  sigset_t before;
  ::pthread_sigmask(SIG_BLOCK, &stops, &before);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) exec_child(parent, tmpl.c_str(), argv.data(), exec_error[1]);
  const int fork_errno = errno;
  if (pid > 0) {
    pid_ = pid;
    g_children[slot_].store(pid);
  }
  ::pthread_sigmask(SIG_SETMASK, &before, nullptr);
  ::close(exec_error[1]);
  if (pid < 0) {
    ::close(exec_error[0]);
    fail(program.string() + ": cannot start: fork: " + std::strerror(fork_errno));
  }
  int exec_errno = 0;
  ssize_t n = 0;
  while ((n = ::read(exec_error[0], &exec_errno, sizeof exec_errno)) < 0 && errno == EINTR) {
  }
  ::close(exec_error[0]);
  if (n == static_cast<ssize_t>(sizeof exec_errno)) {
    stop();
    fail(program.string() + ": cannot start: " + std::strerror(exec_errno));
  }

  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      g_children[slot_].store(0);
      pid_ = -1;
      fail(program.string() + " exited during start-up (status " + std::to_string(st) + ")");
    }
    if (fs::exists(status_file)) {
      std::ifstream in(status_file);
      status_ = nlohmann::json::parse(in, nullptr, false);
      if (!status_.is_discarded()) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  fail(program.string() + ": no status file within " + std::to_string(timeout.count()) + " ms");
}

void SimProcess::fail(const std::string& message) {
  stop();
  std::error_code ec;
  fs::remove_all(dir_, ec);
  give_back_slot(slot_);
  throw std::runtime_error(message);
}

SimProcess::~SimProcess() {
  stop();
  std::error_code ec;
  fs::remove_all(dir_, ec);
  give_back_slot(slot_);
}

int SimProcess::stop() {
  if (pid_ < 0) return 0;
  pid_ = -1;
  const pid_t pid = g_children[slot_].exchange(0);
  if (pid <= 0) return 0;  // the signal handler has it
  ::kill(pid, SIGTERM);
  int st = 0;
  wait_for(pid, &st);
  return st;
}
std::string SimProcess::control(const std::string& line) const {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  if (fd < 0) return {};
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::string path = control_socket();
  std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
  std::string reply;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
    const std::string msg = line + "\n";
    if (::write(fd, msg.data(), msg.size()) == static_cast<ssize_t>(msg.size())) {
      char c = 0;
      while (::read(fd, &c, 1) == 1 && c != '\n') reply += c;
    }
  }
  ::close(fd);
  return reply;
}

}  // namespace wmaze::app
