// sim::Pty: openpty + cfmakeraw on the slave (docs/arcos.md §7.15); the symlink is replaced atomically.
#include "sim/devices/pty.hpp"

#include <fcntl.h>
#include <pty.h>
#include <sys/inotify.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace wmaze::sim {

Pty::~Pty() {
  hang_up();
  if (inotify_ >= 0) ::close(inotify_);
}

void Pty::open(const std::string& link) {
  hang_up();
  std::array<char, 256> name{};
  termios tio{};
  ::cfmakeraw(&tio);
  ::cfsetispeed(&tio, B9600);
  ::cfsetospeed(&tio, B9600);
  if (::openpty(&master_, &slave_, name.data(), &tio, nullptr) != 0)
    throw PtyError(std::string("openpty: ") + std::strerror(errno));
  slave_path_ = name.data();
  ::tcsetattr(slave_, TCSANOW, &tio);
  const int flags = ::fcntl(master_, F_GETFL);
  ::fcntl(master_, F_SETFL, flags | O_NONBLOCK);
  ::fcntl(master_, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave_, F_SETFD, FD_CLOEXEC);
  // Reads of the slave show up as IN_ACCESS events: how the simulator knows a client took what it wrote.
  if (inotify_ < 0) inotify_ = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (inotify_ >= 0) watch_ = ::inotify_add_watch(inotify_, slave_path_.c_str(), IN_ACCESS);
  if (!link.empty()) link_ = link;
  if (!link_.empty()) {
    namespace fs = std::filesystem;
    const fs::path tmp = link_ + ".new";
    std::error_code ec;
    fs::remove(tmp, ec);
    fs::create_symlink(slave_path_, tmp, ec);
    if (ec) throw PtyError("cannot link " + link_ + " -> " + slave_path_ + ": " + ec.message());
    fs::rename(tmp, link_, ec);
    if (ec) throw PtyError("cannot link " + link_ + " -> " + slave_path_ + ": " + ec.message());
  }
}

bool Pty::client_read() {
  if (inotify_ < 0) return false;
  bool any = false;
  std::array<char, 1024> buf{};
  while (::read(inotify_, buf.data(), buf.size()) > 0) any = true;
  return any;
}

void Pty::hang_up() {
  if (inotify_ >= 0 && watch_ >= 0) ::inotify_rm_watch(inotify_, watch_);
  watch_ = -1;
  // The link goes with the device, as /dev/ttyUSB0 goes when its adapter is unplugged: left behind, it would
  // name a /dev/pts number the kernel hands to the next pty opened on the machine (another simulator's, say), and
  // a client reconnecting meanwhile would open that one.
  if (master_ >= 0 && !link_.empty()) {
    std::error_code ec;
    std::filesystem::remove(link_, ec);
  }
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
  slave_ = master_ = -1;
}

std::size_t Pty::unread_by_client() const {
  int n = 0;
  if (slave_ < 0 || ::ioctl(slave_, FIONREAD, &n) != 0 || n < 0) return 0;
  return static_cast<std::size_t>(n);
}

}  // namespace wmaze::sim
