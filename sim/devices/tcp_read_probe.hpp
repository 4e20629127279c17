// sim::TcpReadProbe: whether the client of a loopback TCP connection has read everything the simulator wrote,
// from the kernel's view of the client's own socket (sock_diag: its receive queue and bytes received).
#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <optional>

namespace wmaze::sim {

// What the kernel says about both ends of the connection, in bytes.
struct TcpQueues {
  std::uint64_t written = 0;         // our bytes handed to TCP (sent once, or still queued)
  std::uint32_t our_unacked = 0;     // SIOCOUTQ on our socket: written but not acknowledged
  std::uint64_t peer_received = 0;   // the client socket's bytes received
  std::uint32_t peer_unread = 0;     // the client socket's receive queue: received, not read by the program
};

class TcpReadProbe {
 public:
  // fd: the simulator's end of an accepted connection. Works when the peer is on this host (loopback).
  explicit TcpReadProbe(int fd);
  TcpReadProbe(const TcpReadProbe&) = delete;
  TcpReadProbe& operator=(const TcpReadProbe&) = delete;
  ~TcpReadProbe();

  // nullopt when the kernel cannot be asked (no sock_diag, or the peer socket is not on this host).
  [[nodiscard]] std::optional<TcpQueues> queues() const;
  // The client has read all that was written: delivered to its socket and taken out of its receive queue.
  [[nodiscard]] std::optional<bool> peer_has_read_all() const;
  [[nodiscard]] bool available() const { return netlink_ >= 0; }

 private:
  int fd_;
  int netlink_ = -1;
  sockaddr_in local_{};
  sockaddr_in peer_{};
};

}  // namespace wmaze::sim
