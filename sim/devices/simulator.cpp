// sim::Simulator: one poll() loop over the ptys and sockets; virtual time advanced 1 ms per tick, paced by the
// clients at --speed max (a tick runs only once every open link's output has been read).
#include "sim/devices/simulator.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <time.h>
#include <sched.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "sim/devices/qemu_backend.hpp"

namespace wmaze::sim {

namespace fs = std::filesystem;

const char* device_name(Device d) { return d == Device::kPioneer ? "pioneer" : "ir"; }

namespace {

void set_nonblocking(int fd) {
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  ::fcntl(fd, F_SETFD, FD_CLOEXEC);
}

int listen_unix(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("socket: " + std::string(std::strerror(errno)));
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof addr.sun_path) throw std::runtime_error(path + ": socket path too long");
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  ::unlink(path.c_str());
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 4) != 0)
    throw std::runtime_error(path + ": cannot listen: " + std::strerror(errno));
  set_nonblocking(fd);
  return fd;
}

int listen_tcp(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("socket: " + std::string(std::strerror(errno)));
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 1) != 0)
    throw std::runtime_error("tcp port " + std::to_string(port) + ": cannot listen: " + std::strerror(errno));
  set_nonblocking(fd);
  return fd;
}

bool write_all(int fd, const void* data, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && (errno == EINTR || errno == EAGAIN)) {
      pollfd pfd{fd, POLLOUT, 0};
      ::poll(&pfd, 1, 100);
      continue;
    }
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

Device parse_device(const std::string& s) {
  if (s == "pioneer") return Device::kPioneer;
  if (s == "ir") return Device::kIr;
  throw std::invalid_argument("unknown device '" + s + "' (pioneer or ir)");
}

}  // namespace

Simulator::Simulator(SimOptions options) : options_(std::move(options)), finder_(options_.scenario) {
  body_ = std::make_unique<RobotBody>(options_.scenario, options_.body);
  camera_server_ = std::make_unique<CameraServer>(options_.scenario, options_.body.noise_seed);
  ir_inputs_ = std::make_unique<RobotBody::IrInputs>(*body_);
  for (int i = 0; i < kDeviceCount; ++i) {
    ports_[static_cast<std::size_t>(i)].uart =
        std::make_unique<DeviceUart>(options_.fault_seed * 2654435761u + static_cast<std::uint64_t>(i));
    ports_[static_cast<std::size_t>(i)].uart->set_faults(options_.faults[static_cast<std::size_t>(i)]);
  }
  server_ = std::make_unique<firmware::arcos::Server>(
      firmware::arcos::Devices{*ports_[0].uart, *body_, *body_, *body_}, firmware::arcos::kP3dxIdentity, body_.get());
  board_ = std::make_unique<firmware::ir::Board>(*ports_[1].uart, *ir_inputs_);
  const auto sip_ms = static_cast<std::uint16_t>(server_->params().sip_cycle_ms);
  const double speed = options_.speed > 0 ? options_.speed : 0.0;
  if (options_.lockstep) {
    if (options_.speed > 0) throw std::invalid_argument("--lockstep needs --speed max");
    if (options_.firmware != "host") throw std::invalid_argument("--lockstep needs --firmware host");
    if (options_.tcp_port > 0) throw std::invalid_argument("--lockstep works over the ptys, not with --tcp");
    lockstep_.emplace();
    for (Port& p : ports_) p.uart->set_lockstep(true);
  }
  body_->set_intervals(sip_ms, speed > 0 ? static_cast<std::uint16_t>(std::lround(sip_ms / speed)) : 0);
  if ((options_.watchdog_wall || options_.inter_byte_timeout_ms != firmware::link::kDefaultInterByteTimeoutMs) &&
      options_.firmware != "host") {
    throw std::invalid_argument("--watchdog wall and --inter-byte-timeout need --firmware host (the images keep their own)");
  }
  if (options_.inter_byte_timeout_ms < 0 || options_.inter_byte_timeout_ms > 60000)
    throw std::invalid_argument("--inter-byte-timeout: want 0 (never) to 60000 ms");
  server_->set_inter_byte_timeout_ms(static_cast<std::uint16_t>(options_.inter_byte_timeout_ms));
  board_->set_inter_byte_timeout_ms(static_cast<std::uint16_t>(options_.inter_byte_timeout_ms));
  server_->set_external_watchdog(options_.watchdog_wall);
  watchdog_frame_wall_ms_ = wall_ms();
}

Simulator::~Simulator() {
  qemu_.reset();  // the boards go first
  for (int fd : {camera_listen_, control_listen_, tcp_listen_, tcp_client_})
    if (fd >= 0) ::close(fd);
  for (auto* list : {&camera_clients_, &control_clients_})
    for (Client& c : *list)
      if (c.fd >= 0) ::close(c.fd);
  for (Port& p : ports_) p.pty.hang_up();
  if (!camera_path_.empty()) ::unlink(camera_path_.c_str());
  if (!control_path_.empty()) ::unlink(control_path_.c_str());
  if (own_dir_) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
}

std::int64_t Simulator::wall_ms() const {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::int64_t Simulator::wall_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void Simulator::open_port(Device d) {
  Port& p = ports_[static_cast<std::size_t>(d)];
  p.pty.open(dir_ + "/" + device_name(d));
  p.fd_uart.emplace(p.pty.master_fd());
  if (d != Device::kPioneer || tcp_client_ < 0) p.uart->set_transport(&*p.fd_uart);
  p.back_at_wall_ms = -1;
  if (!qemu_) {  // the QEMU loop's holds outlive a reopen (advance_hold releases one whose pty went away)
    p.pace = Pace::kClear;
    p.unread_since_wall_ms = p.answer_deadline_us = -1;
  }
}

void Simulator::reopen_ports(std::int64_t wall) {
  for (int i = 0; i < kDeviceCount; ++i) {
    const Port& p = ports_[static_cast<std::size_t>(i)];
    if (p.back_at_wall_ms >= 0 && wall >= p.back_at_wall_ms) open_port(static_cast<Device>(i));
  }
}

void Simulator::start() {
  if (options_.link_dir.empty()) {
    std::string tmpl = (fs::temp_directory_path() / "wmaze-sim-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp: " + std::string(std::strerror(errno)));
    dir_ = tmpl;
    own_dir_ = true;
  } else {
    dir_ = fs::absolute(options_.link_dir).string();
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (!fs::is_directory(dir_)) throw std::runtime_error("--link-dir " + dir_ + ": not a directory");
  }
  open_port(Device::kPioneer);
  open_port(Device::kIr);
  camera_path_ = dir_ + "/camera.sock";
  control_path_ = dir_ + "/control.sock";
  camera_listen_ = listen_unix(camera_path_);
  control_listen_ = listen_unix(control_path_);
  if (options_.tcp_port > 0) tcp_listen_ = listen_tcp(options_.tcp_port);
  if (options_.firmware != "host") start_qemu();
}

std::string Simulator::status_json() const {
  nlohmann::json j;
  j["pioneer"] = ports_[0].pty.slave_path();
  j["pioneer_link"] = ports_[0].pty.link_path();
  j["ir"] = ports_[1].pty.slave_path();
  j["ir_link"] = ports_[1].pty.link_path();
  j["camera"] = "sim:" + camera_path_;
  j["control"] = control_path_;
  j["tcp"] = options_.tcp_port > 0 ? nlohmann::json(options_.tcp_port) : nlohmann::json(nullptr);
  j["speed"] = options_.speed > 0 ? nlohmann::json(options_.speed) : nlohmann::json("max");
  j["scenario"] = options_.scenario.name;
  j["perception_size"] = finder_.size();
  j["firmware"] = options_.firmware;
  j["lockstep"] = lockstep_.has_value();
  if (qemu_) j["qemu_pids"] = {qemu_->pid(0), qemu_->pid(1)};  // the ARCOS and IR boards' QEMU processes
  j["pid"] = ::getpid();
  return j.dump();
}

bool Simulator::link_open(Device d) const {
  if (qemu_) return qemu_->session_open(static_cast<int>(d));
  return d == Device::kPioneer ? server_->link().is_open() : board_->link().is_open();
}

void Simulator::set_watcher(Watcher watcher, int period_ms) {
  watcher_ = std::move(watcher);
  watch_period_ms_ = std::max(period_ms, 1);
  next_watch_ms_ = 0;
}

void Simulator::watch(std::int64_t wall) {
  if (!watcher_ || wall < next_watch_ms_) return;
  next_watch_ms_ = wall + watch_period_ms_;
  watcher_(*this);
}

void Simulator::tick() {
  ++now_ms_;
  for (Port& p : ports_) p.uart->set_now(now_ms_);
  body_->step(0.001);
  server_->tick(now_ms_);
  board_->tick(now_ms_);
  for (Port& p : ports_) p.uart->flush_delayed();
  if (options_.watchdog_wall) {
    const std::uint32_t frames = server_->link().decoder_counters().frames;
    const std::int64_t wall = wall_ms();
    if (frames != watchdog_frames_) {
      watchdog_frames_ = frames;
      watchdog_frame_wall_ms_ = wall;
    } else if (wall - watchdog_frame_wall_ms_ > server_->params().watchdog_ms) {
      server_->trip_watchdog();
    }
  }
}

DeviceCounters Simulator::counters(Device d) const {
  const Port& p = ports_[static_cast<std::size_t>(d)];
  const auto& link = d == Device::kPioneer ? server_->link() : board_->link();
  DeviceCounters c;
  c.bytes_in = p.uart->bytes_in();
  c.bytes_out = p.uart->bytes_out();
  const protocol::DecoderCounters& dc = qemu_ ? qemu_->received(static_cast<int>(d)) : link.decoder_counters();
  c.frames = dc.frames;
  c.rejected_bytes = dc.total_rejected_bytes();
  c.bad_checksums = dc.spans(protocol::RejectCause::kBadChecksum);
  c.faults = p.uart->fault_counters();
  c.hang_ups = p.hang_ups;
  c.frames_sent = qemu_ ? qemu_->session_packets(static_cast<int>(d)) : p.uart->writes();
  return c;
}

void Simulator::hang_up(Device d, int down_ms) {
  Port& p = ports_[static_cast<std::size_t>(d)];
  if (p.uart->transport() == (p.fd_uart ? &*p.fd_uart : nullptr)) p.uart->set_transport(nullptr);
  p.fd_uart.reset();
  p.pty.hang_up();
  ++p.hang_ups;
  p.back_at_wall_ms = wall_ms() + std::max(down_ms, 0);
}

void Simulator::set_faults(Device d, const FaultRates& rates) { ports_[static_cast<std::size_t>(d)].uart->set_faults(rates); }

std::string Simulator::control(const std::string& line) {
  std::istringstream in(line);
  std::string verb;
  in >> verb;
  try {
    if (verb == "hangup") {
      std::string dev;
      int ms = 500;
      in >> dev >> ms;
      hang_up(parse_device(dev), ms);
      return "ok";
    }
    if (verb == "faults") {
      std::string dev, kv;
      in >> dev;
      const Device d = parse_device(dev);
      FaultRates r = ports_[static_cast<std::size_t>(d)].uart->faults();
      while (in >> kv) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos) throw std::invalid_argument("want key=value, got '" + kv + "'");
        set_fault(r, std::string_view(kv).substr(0, eq), std::string_view(kv).substr(eq + 1));
      }
      set_faults(d, r);
      return "ok";
    }
    if (verb == "pose") {
      double x = 0, y = 0, th = 0;
      if (!(in >> x >> y >> th)) throw std::invalid_argument("pose X_M Y_M TH_DEG");
      body_->set_pose({x, y, th * std::numbers::pi / 180.0});
      return "ok";
    }
    if (verb == "stat") {
      nlohmann::json j;
      j["time_ms"] = now_ms_;
      j["pose"] = {body_->pose().x_m, body_->pose().y_m, body_->pose().heading_rad};
      j["enabled"] = body_->enabled();
      j["wheels_mm_s"] = {body_->commanded().left_mm_s, body_->commanded().right_mm_s};
      j["watchdog_tripped"] = qemu_ ? qemu_->watchdog_tripped() : server_->watchdog_tripped();
      j["sips"] = qemu_ ? qemu_->session_packets(0) : server_->sips_sent();
      j["camera_frames"] = frames_served_;
      if (lockstep_) j["lockstep"] = {{"reports", lockstep_->reports()}, {"rebases", lockstep_->rebases()}};
      if (qemu_) {
        j["qemu"] = {{"board_ms", {qemu_->board_ms(0), qemu_->board_ms(1)}},
                     {"pauses", {qemu_->pauses(0), qemu_->pauses(1)}},
                     {"link_frames", {qemu_->link_frames(0), qemu_->link_frames(1)}},
                     {"sim_commands", qemu_->sim_commands()}};
      }
      j["camera_images"] = camera_server_->images_served();
      for (Device d : {Device::kPioneer, Device::kIr}) {
        const DeviceCounters c = counters(d);
        j[device_name(d)] = {{"bytes_in", c.bytes_in},          {"bytes_out", c.bytes_out},
                             {"frames", c.frames},              {"rejected_bytes", c.rejected_bytes},
                             {"bad_checksums", c.bad_checksums}, {"dropped", c.faults.dropped},
                             {"corrupted", c.faults.corrupted}, {"delayed", c.faults.delayed},
                             {"hang_ups", c.hang_ups},          {"open", link_open(d)}};
      }
      return j.dump();
    }
    if (verb == "idle") {  // a host's lockstep report: no answer
      const std::optional<HostReport> r = parse_host_report(line);
      if (!r) return "error: idle OPEN READ WRITTEN OPEN READ WRITTEN (pioneer, ir)";
      if (lockstep_) lockstep_->report(*r, wall_ms());
      return "";
    }
    if (verb == "quit") {
      quit_ = true;
      return "ok";
    }
  } catch (const std::exception& e) {
    return std::string("error: ") + e.what();
  }
  return "error: unknown command '" + verb + "' (hangup, faults, pose, stat, idle, quit)";
}

void Simulator::accept_clients(int listen_fd, std::vector<Client>& clients) {
  for (;;) {
    const int fd = ::accept(listen_fd, nullptr, nullptr);
    if (fd < 0) return;
    set_nonblocking(fd);
    clients.push_back({fd, {}});
  }
}

void Simulator::serve_camera(Client& c) {
  std::array<char, 64> buf{};
  for (;;) {
    const ssize_t n = ::read(c.fd, buf.data(), buf.size());
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
      ::close(c.fd);
      c.fd = -1;
      return;
    }
    if (n < 0) return;
    for (ssize_t i = 0; i < n; ++i) {
      std::vector<std::uint8_t> out;
      if (!camera_server_->answer(buf[static_cast<std::size_t>(i)], body_->pose(), out)) continue;
      write_all(c.fd, out.data(), out.size());
      ++frames_served_;
    }
  }
}

void Simulator::serve_control(Client& c) {
  std::array<char, 256> buf{};
  for (;;) {
    const ssize_t n = ::read(c.fd, buf.data(), buf.size());
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
      ::close(c.fd);
      c.fd = -1;
      return;
    }
    if (n < 0) return;
    c.in.append(buf.data(), static_cast<std::size_t>(n));
    for (auto nl = c.in.find('\n'); nl != std::string::npos; nl = c.in.find('\n')) {
      const std::string reply = control(c.in.substr(0, nl));
      c.in.erase(0, nl + 1);
      if (reply.empty()) continue;
      write_all(c.fd, (reply + "\n").data(), reply.size() + 1);
    }
  }
}

void Simulator::check_tcp() {
  if (tcp_listen_ < 0) return;
  if (tcp_client_ < 0) {
    const int fd = ::accept(tcp_listen_, nullptr, nullptr);
    if (fd < 0) return;
    set_nonblocking(fd);
    // Every packet goes out at once (Nagle would hold a second small write for the client's delayed ACK).
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    tcp_client_ = fd;
    tcp_uart_.emplace(fd);
    tcp_probe_ = std::make_unique<TcpReadProbe>(fd);
    ports_[0].uart->set_transport(&*tcp_uart_);  // a TCP client takes the Pioneer over, as on MobileSim
  }
}

void Simulator::service_io(int timeout_ms) { service_io_us(static_cast<std::int64_t>(timeout_ms) * 1000); }

void Simulator::service_io_us(std::int64_t timeout_us) {
  std::vector<pollfd> fds;
  fds.reserve(16);
  int master_index[kDeviceCount] = {-1, -1};
  for (int i = 0; i < kDeviceCount; ++i) {
    const Port& p = ports_[static_cast<std::size_t>(i)];
    if (p.pty.is_open()) {
      master_index[i] = static_cast<int>(fds.size());
      fds.push_back({p.pty.master_fd(), POLLIN, 0});
    }
  }
  const int tcp_index = tcp_client_ >= 0 ? static_cast<int>(fds.size()) : -1;
  if (tcp_client_ >= 0) fds.push_back({tcp_client_, POLLIN | POLLRDHUP, 0});
  const std::size_t first_listen = fds.size();
  for (int fd : {camera_listen_, control_listen_, tcp_listen_}) fds.push_back({fd, POLLIN, 0});
  const std::size_t first_client = fds.size();
  for (const Client& c : camera_clients_) fds.push_back({c.fd, POLLIN, 0});
  for (const Client& c : control_clients_) fds.push_back({c.fd, POLLIN, 0});
  // A client's read of a pty wakes the max-speed clock (its events are consumed in run()).
  for (const Port& p : ports_)
    if (p.pty.is_open() && p.pty.read_watch_fd() >= 0 && (p.pace == Pace::kWritten || p.pace == Pace::kReading))
      fds.push_back({p.pty.read_watch_fd(), POLLIN, 0});
  const std::size_t first_extra = fds.size();
  for (int fd : extra_poll_fds_) fds.push_back({fd, POLLIN, 0});
  extra_revents_.assign(extra_poll_fds_.size(), 0);

  const timespec ts{static_cast<time_t>(timeout_us / 1000000), static_cast<long>((timeout_us % 1000000) * 1000)};
  const int ready = ::ppoll(fds.data(), fds.size(), &ts, nullptr);
  if (ready <= 0) {
    for (Port& p : ports_) p.uart->set_readable(false);
    return;
  }
  for (std::size_t i = 0; i < extra_poll_fds_.size(); ++i) extra_revents_[i] = fds[first_extra + i].revents;
  for (int i = 0; i < kDeviceCount; ++i) {
    Port& p = ports_[static_cast<std::size_t>(i)];
    const bool tcp_takes = i == 0 && tcp_client_ >= 0;
    if (tcp_takes) {
      p.uart->set_readable((fds[static_cast<std::size_t>(tcp_index)].revents & POLLIN) != 0);
    } else {
      p.uart->set_readable(master_index[i] >= 0 && (fds[static_cast<std::size_t>(master_index[i])].revents & POLLIN) != 0);
    }
  }
  if (tcp_index >= 0 && (fds[static_cast<std::size_t>(tcp_index)].revents & (POLLRDHUP | POLLHUP | POLLERR)) != 0) {
    // The TCP client left: the Pioneer goes back to its pty.
    ::close(tcp_client_);
    tcp_client_ = -1;
    tcp_uart_.reset();
    tcp_probe_.reset();
    ports_[0].uart->set_transport(ports_[0].fd_uart ? &*ports_[0].fd_uart : nullptr);
  }
  if (fds[first_listen].revents & POLLIN) accept_clients(camera_listen_, camera_clients_);
  if (fds[first_listen + 1].revents & POLLIN) accept_clients(control_listen_, control_clients_);
  if (tcp_listen_ >= 0 && (fds[first_listen + 2].revents & POLLIN)) check_tcp();
  std::size_t k = first_client;
  const std::size_t cameras = camera_clients_.size();
  for (std::size_t i = 0; i < cameras && k < fds.size(); ++i, ++k)
    if (fds[k].revents) serve_camera(camera_clients_[i]);
  for (std::size_t i = 0; i < control_clients_.size() && k < fds.size(); ++i, ++k)
    if (fds[k].revents) serve_control(control_clients_[i]);
  std::erase_if(camera_clients_, [](const Client& c) { return c.fd < 0; });
  std::erase_if(control_clients_, [](const Client& c) { return c.fd < 0; });
}

std::array<LinkCounts, kLockstepLinks> Simulator::lockstep_counts() const {
  std::array<LinkCounts, kLockstepLinks> c{};
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Port& p = ports_[i];
    c[i] = {p.fd_uart.has_value() && p.uart->transport() == &*p.fd_uart, p.uart->bytes_delivered(), p.uart->bytes_in()};
  }
  return c;
}

void Simulator::run_lockstep(const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed) && !quit_) {
    const std::int64_t wall = wall_ms();
    reopen_ports(wall);
    watch(wall);
    for (Port& p : ports_) p.uart->prefetch();
    const std::array<LinkCounts, kLockstepLinks> counts = lockstep_counts();
    if (!lockstep_->in_step(counts, wall)) {
      service_io_us(2000);  // a report, the host's bytes or a camera request wakes it
      continue;
    }
    // Output a tick left on the Pioneer's link goes out once the host has taken the IR board's.
    if (ports_[0].uart->has_corked_output()) {
      ports_[0].uart->uncork();
      service_io(0);
      continue;
    }
    service_io(0);  // camera frames and control lines are answered at this moment of virtual time
    // The host holds neither link (before its first open, after its last close): the clock runs in real time.
    const bool host_gone = !lockstep_->engaged(counts);
    if (!host_gone && !lockstep_->may_tick()) {  // the grant is spent: wait for the host
      service_io_us(2000);
      continue;
    }
    for (int i = 0; i < (host_gone ? 1 : 1000) && (host_gone || lockstep_->may_tick()); ++i) {
      const std::array<std::uint64_t, kDeviceCount> before{ports_[0].uart->bytes_sent(), ports_[1].uart->bytes_sent()};
      ports_[0].uart->cork();
      tick();
      lockstep_->ticked();
      const bool ir_wrote = ports_[1].uart->bytes_sent() != before[1];
      if (!ir_wrote || !ports_[0].uart->has_corked_output()) ports_[0].uart->uncork();
      if (ir_wrote || ports_[0].uart->bytes_sent() != before[0] || ports_[0].uart->has_corked_output()) break;
    }
    if (host_gone) service_io(1);
  }
}

// One port's pacing moved on by what its client did since the last look (the table in simulator.hpp); lowers
// wait_us to when the port should be looked at again.
Simulator::Hold Simulator::advance_pace(int device, std::int64_t wall, std::int64_t& wait_us) {
  Port& p = ports_[static_cast<std::size_t>(device)];
  const bool on_pty = p.fd_uart && p.uart->transport() == &*p.fd_uart;
  // A loopback TCP client: the kernel's view of its socket says what it has read (no wake-up event, so the loop
  // polls for it every few microseconds).
  const bool on_tcp = device == 0 && tcp_probe_ && tcp_uart_ && p.uart->transport() == &*tcp_uart_ &&
                      tcp_probe_->available();
  if ((!on_pty && !on_tcp) || !link_open(static_cast<Device>(device))) return Hold::kNone;
  if (on_pty && p.pty.client_read() && p.pace == Pace::kWritten) p.pace = Pace::kReading;
  if (p.pace == Pace::kWritten || p.pace == Pace::kReading) {
    const bool read_all = on_tcp ? tcp_probe_->peer_has_read_all().value_or(true)
                                 : p.pace == Pace::kReading && p.pty.unread_by_client() == 0;
    if (!read_all) {
      if (on_tcp) wait_us = std::min<std::int64_t>(wait_us, 20);
      if (p.unread_since_wall_ms < 0) p.unread_since_wall_ms = wall;
      return wall - p.unread_since_wall_ms >= 1000 ? Hold::kNone : Hold::kWait;  // 1 s: nobody reads this link
    }
    p.unread_since_wall_ms = -1;
    p.pace = answers(device) ? Pace::kAnswering : Pace::kClear;
  }
  if (p.pace == Pace::kAnswering) {
    const std::int64_t now_us = wall_us();
    if (p.answer_deadline_us < 0) p.answer_deadline_us = now_us + options_.response_window_us;
    if (!p.uart->readable() && now_us < p.answer_deadline_us) {
      wait_us = std::min(wait_us, p.answer_deadline_us - now_us);
      return Hold::kWait;
    }
    p.pace = Pace::kClear;
    p.answer_deadline_us = -1;
  }
  return Hold::kLetRun;
}

// --speed max: the clock runs only while every listened-to port is clear; one that waits holds it; with none
// listened to it follows the wall clock.
Simulator::ClockStep Simulator::pace_clock(std::int64_t wall, std::int64_t& wait_us) {
  bool listened = false;
  bool waiting = false;
  for (int i = 0; i < kDeviceCount; ++i) {
    const Hold h = advance_pace(i, wall, wait_us);
    listened = listened || h != Hold::kNone;
    waiting = waiting || h == Hold::kWait;
  }
  if (!listened) return ClockStep::kFollowWall;
  return waiting ? ClockStep::kWait : ClockStep::kRun;
}

// A few ms at once; stop as soon as something was written (bytes the client can read: a byte held back by a delay
// fault is waited for once it goes out), so the next look waits for it.
void Simulator::tick_until_written() {
  service_io(0);
  const std::array<std::uint64_t, kDeviceCount> out_before{ports_[0].uart->bytes_sent(), ports_[1].uart->bytes_sent()};
  // Reads from before the next write do not count (consumed before it, as the client may be quick).
  for (Port& p : ports_) p.pty.client_read();
  for (int i = 0; i < 4; ++i) {
    tick();
    bool wrote = false;
    for (std::size_t k = 0; k < ports_.size(); ++k) {
      Port& p = ports_[k];
      if (p.uart->bytes_sent() == out_before[k]) continue;
      wrote = true;
      p.pace = Pace::kWritten;
      p.answer_deadline_us = -1;
    }
    if (wrote) break;
  }
}

// Real time (or N x): tick until virtual time catches up with the wall clock, then sleep until the next ms.
void Simulator::follow_wall(std::int64_t wall, double speed, WallAnchor& anchor) {
  const double due = static_cast<double>(anchor.virtual_ms) + static_cast<double>(wall - anchor.wall_ms) * speed;
  int ticks = 0;
  while (static_cast<double>(now_ms_) < due && ticks < 2000) {
    if (ticks % 8 == 0) service_io(0);
    tick();
    ++ticks;
  }
  if (ticks >= 2000) anchor = {wall_ms(), now_ms_};  // cannot keep up: drop the backlog instead of running ever later
  const double ahead_ms = (static_cast<double>(now_ms_) + 1.0 - due) / speed;
  service_io(std::clamp(static_cast<int>(std::ceil(ahead_ms)), 0, 20));
}

void Simulator::run(const std::atomic<bool>& stop) {
  if (qemu_) {
    run_qemu(stop);
    return;
  }
  if (lockstep_) {
    run_lockstep(stop);
    return;
  }
  const bool max_speed = options_.speed <= 0.0;
  const double speed = max_speed ? 1.0 : options_.speed;
  WallAnchor anchor{wall_ms(), now_ms_};
  while (!stop.load(std::memory_order_relaxed) && !quit_) {
    const std::int64_t wall = wall_ms();
    reopen_ports(wall);
    watch(wall);
    std::int64_t wait_us = 1000;  // how long to sleep in poll() while a port waits
    switch (max_speed ? pace_clock(wall, wait_us) : ClockStep::kFollowWall) {
      case ClockStep::kRun:
        tick_until_written();
        anchor = {wall_ms(), now_ms_};
        break;
      case ClockStep::kWait:
        service_io_us(std::max<std::int64_t>(wait_us, 0));
        anchor = {wall_ms(), now_ms_};
        break;
      case ClockStep::kFollowWall:
        follow_wall(wall, speed, anchor);
        break;
    }
  }
}

}  // namespace wmaze::sim
