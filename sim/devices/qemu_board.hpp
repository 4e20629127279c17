// sim::QemuBoard: one qemu-system-arm child running a cross-compiled firmware image, its UART0 (client link),
// UART1 (injection link) and QMP monitor on socket pairs this process keeps; the child dies with its parent.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace wmaze::sim {

class QemuError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct QemuBoardOptions {
  std::string qemu = "qemu-system-arm";  // program (PATH is searched when it has no '/')
  std::string machine;                   // -M, e.g. lm3s6965evb
  std::string image;                     // -kernel ELF
  bool warp = false;                     // -icount sleep=off: virtual time jumps over idle (else real time)
  std::string log;                       // QEMU's stdout/stderr go here (empty: /dev/null)
};

// A byte stream to the child (non-blocking socket) with a queue for what the socket did not take.
class QemuStream {
 public:
  QemuStream() = default;
  explicit QemuStream(int fd) : fd_(fd) {}
  [[nodiscard]] int fd() const { return fd_; }
  // Queues and writes what the socket takes now.
  void write(std::span<const std::uint8_t> bytes);
  // Writes what is queued; true when nothing is left.
  bool flush();
  [[nodiscard]] bool pending() const { return !queue_.empty(); }
  // Bytes written that the peer has not read yet (this queue plus the socket's, SIOCOUTQ).
  [[nodiscard]] std::size_t unread() const;
  // Reads what is there (non-blocking); false once the peer has gone.
  bool read(std::vector<std::uint8_t>& out);
  void close();

 private:
  int fd_ = -1;
  std::vector<std::uint8_t> queue_;
};

class QemuBoard {
 public:
  QemuBoard() = default;
  QemuBoard(const QemuBoard&) = delete;
  QemuBoard& operator=(const QemuBoard&) = delete;
  ~QemuBoard();

  // Starts the child (-icount shift=4, UART0/UART1 and QMP on socket pairs, PR_SET_PDEATHSIG). Throws QemuError.
  void start(const QemuBoardOptions& options);
  // SIGKILL and reap (also done by the destructor); idempotent.
  void kill();
  [[nodiscard]] bool running() const { return pid_ > 0; }
  // Whether the child has exited (reaps it); its exit status in `status`.
  bool exited(int& status);
  [[nodiscard]] pid_t pid() const { return pid_; }

  QemuStream& uart0() { return uart0_; }
  QemuStream& uart1() { return uart1_; }
  [[nodiscard]] int qmp_fd() const { return qmp_.fd(); }
  // QMP: reads the greeting and replies; sends qmp_capabilities once greeted, then queued commands.
  void service_qmp();
  // Pauses / resumes the virtual CPU (QMP stop / cont); only sends when the wanted state changes.
  void set_paused(bool paused);
  [[nodiscard]] bool paused() const { return paused_; }
  [[nodiscard]] std::uint64_t pauses() const { return pauses_; }

 private:
  void qmp_send(const std::string& command);

  pid_t pid_ = -1;
  QemuStream uart0_, uart1_, qmp_;
  std::string qmp_in_;
  bool qmp_ready_ = false;
  std::vector<std::string> qmp_queue_;
  bool paused_ = false;
  std::uint64_t pauses_ = 0;
};

// The qemu-system-arm program to run: `override_path` if given, else qemu-system-arm from PATH. Throws QemuError
// naming what is missing.
[[nodiscard]] std::string find_qemu(const std::string& override_path);

}  // namespace wmaze::sim
