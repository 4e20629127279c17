// sim::Simulator: the firmware cores (ARCOS server, IR board; firmware/ports/host) bound to a RobotBody in
// sim/world's arena and to one pty each; camera frames and a control channel on Unix sockets; optional TCP;
// a virtual clock at real time, N x real time, or as fast as the clients read (--speed max).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "firmware/core/arcos/server.hpp"
#include "firmware/core/ir/board.hpp"
#include "firmware/ports/host/fd_uart.hpp"
#include "sim/devices/camera_server.hpp"
#include "sim/devices/device_uart.hpp"
#include "sim/devices/lockstep.hpp"
#include "sim/devices/pty.hpp"
#include "sim/devices/robot_body.hpp"
#include "sim/devices/tcp_read_probe.hpp"
#include "sim/world/blob_finder.hpp"
#include "sim/world/scenario.hpp"

namespace wmaze::sim {

class QemuBackend;

enum class Device : std::uint8_t { kPioneer = 0, kIr = 1 };
inline constexpr int kDeviceCount = 2;
[[nodiscard]] const char* device_name(Device d);

struct SimOptions {
  world::Scenario scenario;
  std::string link_dir;      // DIR/pioneer, DIR/ir (and DIR/camera.sock, DIR/control.sock); empty: a temp dir
  double speed = 1.0;        // x real time; <= 0: as fast as the clients read (max)
  int tcp_port = 0;          // > 0: also serve the Pioneer on 127.0.0.1:PORT
  BodyOptions body{};
  std::array<FaultRates, kDeviceCount> faults{};
  std::uint64_t fault_seed = 1;
  // --speed max: how long (wall microseconds) the clock waits for a client's answer after it read a packet.
  int response_window_us = 150;
  // --speed max --lockstep: the clock runs only as the host's reports on the control socket allow (lockstep.hpp);
  // it does not run at all before the first report.
  bool lockstep = false;
  // The ARCOS watchdog in wall time (host firmware only): for clients that refresh their commands by a wall
  // clock (ARIA: every 500 ms) at --speed max, where the 2 s of robot time pass between two refreshes.
  bool watchdog_wall = false;
  // The firmware links' inter-byte timeout, board ms (host firmware only; the images have the default).
  int inter_byte_timeout_ms = firmware::link::kDefaultInterByteTimeoutMs;
  // "host": the cores through the host port; "qemu:<board>": the cross images under qemu-system-arm.
  std::string firmware = "host";
  std::string qemu_program;    // empty: qemu-system-arm from PATH
  std::string qemu_image_dir;  // holds arcos-<board>.elf and ir-<board>.elf
};

struct DeviceCounters {
  std::uint64_t bytes_in = 0;
  std::uint64_t bytes_out = 0;
  std::uint32_t frames = 0;
  std::uint32_t rejected_bytes = 0;
  std::uint32_t bad_checksums = 0;
  FaultCounters faults{};
  std::uint32_t hang_ups = 0;
  // Frames the device sent its client (host firmware: its links' writes; QEMU: the session packets relayed).
  std::uint64_t frames_sent = 0;
};

class Simulator {
 public:
  explicit Simulator(SimOptions options);
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;
  ~Simulator();

  // Creates the ptys, links and sockets. Throws PtyError / std::runtime_error.
  void start();
  // The status (pty paths, links, camera endpoint, control socket, speed, scenario) as one JSON object.
  [[nodiscard]] std::string status_json() const;
  // Runs until stop becomes true (or a control "quit").
  void run(const std::atomic<bool>& stop);
  // One millisecond of virtual time.
  void tick();

  [[nodiscard]] std::uint32_t now_ms() const { return now_ms_; }
  [[nodiscard]] const RobotBody& body() const { return *body_; }
  [[nodiscard]] RobotBody& body() { return *body_; }
  [[nodiscard]] const firmware::arcos::Server& server() const { return *server_; }
  [[nodiscard]] const firmware::ir::Board& board() const { return *board_; }
  [[nodiscard]] DeviceCounters counters(Device d) const;
  // Whether the device's client has a session open (its handshake done, not closed since).
  [[nodiscard]] bool link_open(Device d) const;
  // The firmware runs under QEMU (processor in the loop): the host port's cores (server(), board()) stand idle.
  [[nodiscard]] bool on_qemu() const { return qemu_ != nullptr; }
  [[nodiscard]] const world::Scenario& scenario() const { return options_.scenario; }
  // A watcher of the running simulator (wmaze-sim --view): run() calls it between two ticks, at most once every
  // period_ms of wall time. It only reads, so a run with one is the run without (and must not take long).
  using Watcher = std::function<void(const Simulator&)>;
  void set_watcher(Watcher watcher, int period_ms);
  // Faults on demand: close the device's pty now, bring a new one back (same link) after down_ms of wall time.
  void hang_up(Device d, int down_ms);
  void set_faults(Device d, const FaultRates& rates);
  // A control line ("hangup pioneer 500", "faults ir corrupt=0.01", "pose 1 2 90", "stat", "quit"); the reply.
  std::string control(const std::string& line);

 private:
  // One port's pacing at --speed max: what the clock waits for from the port's client. The transitions, in one
  // place (advance_pace(), and advance_hold() for the QEMU boards; docs/sil.md "Pacing at --speed max"):
  //
  //   state       event                                                    next
  //   any         a tick wrote to the port (QEMU: the board sent a packet)  kWritten
  //   any         the pty is opened again (host firmware)                  kClear
  //   kWritten    the client read from the pty (IN_ACCESS on the slave)    kReading
  //   kWritten    TCP: the peer has read every byte (TcpReadProbe)         kAnswering (Pioneer), kClear (IR board)
  //   kReading    the pty's input queue is empty                           kAnswering (Pioneer), kClear (IR board)
  //   kAnswering  the client wrote (QEMU: a frame arrived), or             kClear
  //               response_window_us of wall time passed
  //   kWritten,   1 s of wall time unread: nobody reads the link           host: stays, but no longer holds the
  //   kReading                                                             clock; QEMU: kClear
  //   kWritten,   QEMU: the link left its pty                              kClear
  //   kReading
  //
  // kWritten, kReading and kAnswering hold the clock (QEMU: pause the board); kClear lets it run. The IR board just
  // reports, so only the Pioneer is given a moment to answer (a host reacts to a SIP at once, and its command
  // should land at the virtual time it was meant for).
  enum class Pace : std::uint8_t { kClear, kWritten, kReading, kAnswering };
  // What one port's pacing asks of the clock this turn.
  enum class Hold : std::uint8_t { kNone, kLetRun, kWait };
  // The clock at one turn of run()'s loop (pace_clock() chooses):
  //   kFollowWall  --speed 1 or N, or --speed max with no port listened to (none open, or all unread for 1 s):
  //                virtual time follows the wall clock x N (x 1) from an anchor, re-anchored after the other two
  //   kRun         --speed max, every listened-to port kClear: up to 4 ticks, stopping at the first that writes
  //   kWait        --speed max, a listened-to port kWritten, kReading or kAnswering: poll until it moves on
  enum class ClockStep : std::uint8_t { kFollowWall, kRun, kWait };
  // Virtual time at --speed 1 or N: now_ms_ is due to be virtual_ms + (wall - wall_ms) x speed.
  struct WallAnchor {
    std::int64_t wall_ms;
    std::uint32_t virtual_ms;
  };

  struct Port {
    Pty pty;
    std::optional<firmware::host::FdUart> fd_uart;
    std::unique_ptr<DeviceUart> uart;
    std::int64_t back_at_wall_ms = -1;  // hung up: reopen at this wall time
    std::uint32_t hang_ups = 0;
    Pace pace = Pace::kClear;
    std::int64_t unread_since_wall_ms = -1;  // kWritten, kReading: since when the output has waited unread
    std::int64_t answer_deadline_us = -1;    // kAnswering: the end of the response window (set on its first look)
  };
  struct Client {
    int fd = -1;
    std::string in;
  };

  void open_port(Device d);
  // Reopens the hung-up ports whose down time is over.
  void reopen_ports(std::int64_t wall);
  // --speed max: the Pioneer is given a moment to answer what it read (response_window_us > 0).
  [[nodiscard]] bool answers(int device) const { return device == 0 && options_.response_window_us > 0; }
  // The pacing machine (the table above): one port's transitions, the clock's step from all ports, and the steps.
  Hold advance_pace(int device, std::int64_t wall, std::int64_t& wait_us);
  ClockStep pace_clock(std::int64_t wall, std::int64_t& wait_us);
  void tick_until_written();
  void follow_wall(std::int64_t wall, double speed, WallAnchor& anchor);
  void service_io(int timeout_ms);
  // Calls the watcher when its period is over.
  void watch(std::int64_t wall);
  void service_io_us(std::int64_t timeout_us);
  void accept_clients(int listen_fd, std::vector<Client>& clients);
  void serve_camera(Client& c);
  void serve_control(Client& c);
  void check_tcp();
  [[nodiscard]] std::int64_t wall_ms() const;
  [[nodiscard]] static std::int64_t wall_us();
  // The processor-in-the-loop backend (simulator_qemu.cpp).
  void start_qemu();
  void run_qemu(const std::atomic<bool>& stop);
  struct QemuHold;
  bool advance_hold(int device, QemuHold& h, std::int64_t wall, std::int64_t now_us, std::int64_t& timeout_us);
  // --lockstep: the max-speed clock held by the host's reports instead of by what the ptys show.
  void run_lockstep(const std::atomic<bool>& stop);
  [[nodiscard]] std::array<LinkCounts, kLockstepLinks> lockstep_counts() const;

  SimOptions options_;
  std::unique_ptr<RobotBody> body_;
  std::unique_ptr<RobotBody::IrInputs> ir_inputs_;
  std::array<Port, kDeviceCount> ports_;
  std::unique_ptr<firmware::arcos::Server> server_;
  std::unique_ptr<firmware::ir::Board> board_;
  world::BlobFinder finder_;
  std::unique_ptr<CameraServer> camera_server_;  // the camera socket's answers (F, I, C)
  std::uint32_t now_ms_ = 0;
  // --watchdog wall: the Pioneer link's good frames so far, and the wall time the count last changed.
  std::uint32_t watchdog_frames_ = 0;
  std::int64_t watchdog_frame_wall_ms_ = 0;
  std::string dir_;
  bool own_dir_ = false;
  std::string camera_path_, control_path_;
  int camera_listen_ = -1, control_listen_ = -1, tcp_listen_ = -1;
  int tcp_client_ = -1;
  std::optional<firmware::host::FdUart> tcp_uart_;
  std::unique_ptr<TcpReadProbe> tcp_probe_;  // --speed max paces a TCP client by what it has read
  std::vector<Client> camera_clients_, control_clients_;
  bool quit_ = false;
  std::uint64_t frames_served_ = 0;
  std::unique_ptr<QemuBackend> qemu_;
  std::optional<Lockstep> lockstep_;
  // Further descriptors service_io polls (the QEMU sockets), and what it saw on them.
  std::vector<int> extra_poll_fds_;
  std::vector<short> extra_revents_;
  Watcher watcher_;
  int watch_period_ms_ = 33;
  std::int64_t next_watch_ms_ = 0;
};

}  // namespace wmaze::sim
