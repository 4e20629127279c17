// sim::QemuBoard: fork + exec of qemu-system-arm with pre-connected socket chardevs (fd=N), QMP stop/cont.
#include "sim/devices/qemu_board.hpp"

#include <fcntl.h>
#include <signal.h>
#include <linux/sockios.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <utility>

namespace wmaze::sim {

namespace {

void make_nonblocking(int fd) {
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  ::fcntl(fd, F_SETFD, FD_CLOEXEC);
}

}  // namespace

std::string find_qemu(const std::string& override_path) {
  const std::string name = override_path.empty() ? "qemu-system-arm" : override_path;
  if (name.find('/') != std::string::npos) {
    if (::access(name.c_str(), X_OK) != 0) throw QemuError("--qemu " + name + ": not an executable file");
    return name;
  }
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t pos = 0;
  while (pos <= dirs.size()) {
    const std::size_t colon = dirs.find(':', pos);
    const std::string dir = dirs.substr(pos, colon == std::string::npos ? std::string::npos : colon - pos);
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (colon == std::string::npos) break;
    pos = colon + 1;
  }
  throw QemuError(name + " is not installed (not found in PATH): install qemu-system-arm, or give --qemu PATH");
}

void QemuStream::write(std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) return;
  queue_.insert(queue_.end(), bytes.begin(), bytes.end());
  flush();
}

bool QemuStream::flush() {
  while (fd_ >= 0 && !queue_.empty()) {
    const ssize_t n = ::send(fd_, queue_.data(), queue_.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    queue_.erase(queue_.begin(), queue_.begin() + n);
  }
  return queue_.empty();
}

std::size_t QemuStream::unread() const {
  int n = 0;
  if (fd_ < 0 || ::ioctl(fd_, SIOCOUTQ, &n) != 0 || n < 0) n = 0;
  return queue_.size() + static_cast<std::size_t>(n);
}

bool QemuStream::read(std::vector<std::uint8_t>& out) {
  if (fd_ < 0) return false;
  std::array<std::uint8_t, 4096> buf{};
  for (;;) {
    const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT);
    if (n > 0) {
      out.insert(out.end(), buf.begin(), buf.begin() + n);
      continue;
    }
    if (n == 0) return false;
    return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
  }
}

void QemuStream::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  queue_.clear();
}

QemuBoard::~QemuBoard() { kill(); }

void QemuBoard::start(const QemuBoardOptions& o) {
  if (::access(o.image.c_str(), R_OK) != 0) throw QemuError("firmware image " + o.image + " is missing (build it: cmake --build build)");
  std::array<std::array<int, 2>, 3> pairs{};
  for (auto& p : pairs) {
    if (::socketpair(AF_UNIX, SOCK_STREAM, 0, p.data()) != 0) throw QemuError(std::string("socketpair: ") + std::strerror(errno));
  }
  // The child's ends become fds 3, 4, 5.
  const std::vector<std::string> args = {o.qemu, "-M", o.machine, "-nographic", "-monitor", "none", "-icount",
                                         std::string("shift=4,sleep=") + (o.warp ? "off" : "on"), "-kernel", o.image,
                                         "-chardev", "socket,id=uart0,fd=3", "-serial", "chardev:uart0",
                                         "-chardev", "socket,id=uart1,fd=4", "-serial", "chardev:uart1",
                                         "-chardev", "socket,id=qmp,fd=5", "-mon", "chardev=qmp,mode=control"};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log_path = o.log;
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw QemuError(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Child: die with the simulator, own process group (a terminal's Ctrl-C is the simulator's to handle).
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::setpgid(0, 0);
    std::array<int, 3> high{};
    for (std::size_t i = 0; i < 3; ++i) high[i] = ::fcntl(pairs[i][1], F_DUPFD, 64);
    for (std::size_t i = 0; i < 3; ++i) {
      if (high[i] < 0 || ::dup2(high[i], static_cast<int>(3 + i)) < 0) ::_exit(127);
    }
    const int null = ::open("/dev/null", O_RDWR);
    const int log = log_path.empty() ? null : ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (null >= 0) ::dup2(null, 0);
    if (log >= 0) {
      ::dup2(log, 1);
      ::dup2(log, 2);
    }
    ::close_range(6, ~0U, 0);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGPIPE, SIG_DFL);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  pid_ = pid;
  for (std::size_t i = 0; i < 3; ++i) {
    ::close(pairs[i][1]);
    make_nonblocking(pairs[i][0]);
  }
  uart0_ = QemuStream(pairs[0][0]);
  uart1_ = QemuStream(pairs[1][0]);
  qmp_ = QemuStream(pairs[2][0]);
}

bool QemuBoard::exited(int& status) {
  if (pid_ <= 0) return true;
  if (::waitpid(pid_, &status, WNOHANG) == pid_) {
    pid_ = -1;
    return true;
  }
  return false;
}

void QemuBoard::kill() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }
  uart0_.close();
  uart1_.close();
  qmp_.close();
}

void QemuBoard::qmp_send(const std::string& command) {
  if (!qmp_ready_) {
    qmp_queue_.push_back(command);
    return;
  }
  const std::string line = "{\"execute\": \"" + command + "\"}\n";
  qmp_.write({reinterpret_cast<const std::uint8_t*>(line.data()), line.size()});
}

void QemuBoard::service_qmp() {
  std::vector<std::uint8_t> in;
  qmp_.read(in);
  qmp_in_.append(in.begin(), in.end());
  for (auto nl = qmp_in_.find('\n'); nl != std::string::npos; nl = qmp_in_.find('\n')) {
    const std::string line = qmp_in_.substr(0, nl);
    qmp_in_.erase(0, nl + 1);
    if (!qmp_ready_ && line.find("\"QMP\"") != std::string::npos) {
      const std::string caps = "{\"execute\": \"qmp_capabilities\"}\n";
      qmp_.write({reinterpret_cast<const std::uint8_t*>(caps.data()), caps.size()});
      qmp_ready_ = true;
      for (const std::string& c : std::exchange(qmp_queue_, {})) qmp_send(c);
    }
  }
  qmp_.flush();
}

void QemuBoard::set_paused(bool paused) {
  if (paused == paused_ || pid_ <= 0) return;
  paused_ = paused;
  if (paused) ++pauses_;
  qmp_send(paused ? "stop" : "cont");
}

}  // namespace wmaze::sim
