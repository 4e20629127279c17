// robot::SimClock: the host's half of wmaze-sim's lockstep clock (docs/sil.md §Lockstep). Each time the host is
// about to block waiting for its devices, it tells the simulator on its control socket how many bytes it has
// read from and written to each link; the simulator's clock runs only while it has taken in everything. A run
// through the simulator then depends on the seed alone, not on how the two processes were scheduled.
#pragma once

#include <cstdint>
#include <string>

#include <asio/io_context.hpp>
#include <asio/local/stream_protocol.hpp>

#include "robot/link_session.hpp"

namespace wmaze::robot {

class SimClock {
 public:
  // Connects to the control socket and installs the report as the io_context's idle hook; throws LinkError.
  // Both sessions must run on `io` and outlive the clock.
  SimClock(asio::io_context& io, const std::string& control_socket, const LinkSession& pioneer, const LinkSession& ir);
  SimClock(const SimClock&) = delete;
  SimClock& operator=(const SimClock&) = delete;
  ~SimClock();

  // One report ("idle OPEN READ WRITTEN OPEN READ WRITTEN"); run by the hook, or by hand.
  void report();
  [[nodiscard]] std::uint64_t reports() const { return reports_; }

 private:
  asio::io_context& io_;
  asio::local::stream_protocol::socket socket_;
  const LinkSession& pioneer_;
  const LinkSession& ir_;
  std::uint64_t reports_ = 0;
};

}  // namespace wmaze::robot
