// robot::SimClock: reports go out on the control socket as text lines, which get no answer.
#include "robot/sim_clock.hpp"

#include <cstdio>
#include <system_error>

#include <asio/write.hpp>

#include "io/idle_hook.hpp"

namespace wmaze::robot {

SimClock::SimClock(asio::io_context& io, const std::string& control_socket, const LinkSession& pioneer,
                   const LinkSession& ir)
    : io_(io), socket_(io), pioneer_(pioneer), ir_(ir) {
  std::error_code ec;
  socket_.connect(asio::local::stream_protocol::endpoint(control_socket), ec);
  if (ec) throw LinkError("simulator clock: cannot connect to " + control_socket + ": " + ec.message());
  io::set_idle_hook(io_, [this] { report(); });
}

SimClock::~SimClock() { io::set_idle_hook(io_, nullptr); }

void SimClock::report() {
  auto link = [](const LinkSession& s) { return s.is_open() && !s.lost() ? 1 : 0; };
  char line[160];
  const int n = std::snprintf(line, sizeof line, "idle %d %llu %llu %d %llu %llu\n", link(pioneer_),
                              static_cast<unsigned long long>(pioneer_.bytes_read()),
                              static_cast<unsigned long long>(pioneer_.bytes_written()), link(ir_),
                              static_cast<unsigned long long>(ir_.bytes_read()),
                              static_cast<unsigned long long>(ir_.bytes_written()));
  std::error_code ec;
  asio::write(socket_, asio::buffer(line, static_cast<std::size_t>(n)), ec);
  // A simulator that went away stops the links too, which the sessions report; the clock has nothing to add.
  if (!ec) ++reports_;
}

}  // namespace wmaze::robot
