// sim::TcpReadProbe: one NETLINK_SOCK_DIAG exact lookup of the client's socket (INET_DIAG_INFO: tcp_info) per call.
#include "sim/devices/tcp_read_probe.hpp"

#include <arpa/inet.h>
#include <linux/inet_diag.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <linux/sock_diag.h>
#include <linux/sockios.h>
#include <linux/tcp.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

namespace wmaze::sim {

namespace {

std::optional<tcp_info> own_info(int fd) {
  tcp_info info{};
  socklen_t len = sizeof info;
  if (::getsockopt(fd, IPPROTO_TCP, TCP_INFO, &info, &len) != 0) return std::nullopt;
  return info;
}

}  // namespace

TcpReadProbe::TcpReadProbe(int fd) : fd_(fd) {
  socklen_t len = sizeof local_;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&local_), &len) != 0 || local_.sin_family != AF_INET) return;
  len = sizeof peer_;
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&peer_), &len) != 0 || peer_.sin_family != AF_INET) return;
  netlink_ = ::socket(AF_NETLINK, SOCK_DGRAM | SOCK_CLOEXEC, NETLINK_SOCK_DIAG);
}

TcpReadProbe::~TcpReadProbe() {
  if (netlink_ >= 0) ::close(netlink_);
}

std::optional<TcpQueues> TcpReadProbe::queues() const {
  if (netlink_ < 0) return std::nullopt;
  struct Request {
    nlmsghdr header;
    inet_diag_req_v2 req;
  } request{};
  request.header.nlmsg_len = sizeof request;
  request.header.nlmsg_type = SOCK_DIAG_BY_FAMILY;
  request.header.nlmsg_flags = NLM_F_REQUEST;
  request.req.sdiag_family = AF_INET;
  request.req.sdiag_protocol = IPPROTO_TCP;
  request.req.idiag_ext = 1u << (INET_DIAG_INFO - 1);
  request.req.idiag_states = ~0u;
  // The client's socket: its source is our peer, its destination us.
  request.req.id.idiag_sport = peer_.sin_port;
  request.req.id.idiag_dport = local_.sin_port;
  request.req.id.idiag_src[0] = peer_.sin_addr.s_addr;
  request.req.id.idiag_dst[0] = local_.sin_addr.s_addr;
  request.req.id.idiag_cookie[0] = INET_DIAG_NOCOOKIE;
  request.req.id.idiag_cookie[1] = INET_DIAG_NOCOOKIE;
  sockaddr_nl kernel{};
  kernel.nl_family = AF_NETLINK;
  if (::sendto(netlink_, &request, sizeof request, 0, reinterpret_cast<sockaddr*>(&kernel), sizeof kernel) < 0)
    return std::nullopt;
  alignas(nlmsghdr) std::array<std::uint8_t, 1024> buf{};
  const ssize_t n = ::recv(netlink_, buf.data(), buf.size(), 0);
  if (n <= 0) return std::nullopt;
  const auto* h = reinterpret_cast<const nlmsghdr*>(buf.data());
  if (!NLMSG_OK(h, static_cast<unsigned>(n)) || h->nlmsg_type != SOCK_DIAG_BY_FAMILY) return std::nullopt;
  const auto* msg = static_cast<const inet_diag_msg*>(NLMSG_DATA(h));
  TcpQueues q;
  q.peer_unread = msg->idiag_rqueue;
  bool have_info = false;
  auto attr_len = static_cast<int>(h->nlmsg_len - NLMSG_LENGTH(sizeof *msg));
  for (auto* a = reinterpret_cast<const rtattr*>(msg + 1); RTA_OK(a, attr_len); a = RTA_NEXT(a, attr_len)) {
    if (a->rta_type != INET_DIAG_INFO) continue;
    tcp_info info{};
    std::memcpy(&info, RTA_DATA(a), std::min<std::size_t>(RTA_PAYLOAD(a), sizeof info));
    q.peer_received = info.tcpi_bytes_received;
    have_info = true;
  }
  const auto mine = own_info(fd_);
  if (!have_info || !mine) return std::nullopt;
  q.written = mine->tcpi_bytes_sent - mine->tcpi_bytes_retrans + mine->tcpi_notsent_bytes;
  int unacked = 0;
  if (::ioctl(fd_, SIOCOUTQ, &unacked) == 0) q.our_unacked = static_cast<std::uint32_t>(unacked);
  return q;
}

std::optional<bool> TcpReadProbe::peer_has_read_all() const {
  const auto q = queues();
  if (!q) return std::nullopt;
  return q->peer_received >= q->written && q->peer_unread == 0;
}

}  // namespace wmaze::sim
