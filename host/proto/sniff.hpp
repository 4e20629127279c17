// proto::sniff: a man in the middle between a client and a device (`wmaze-proto sniff`): a pty for the client, the
// device opened as a serial port, pty or tcp:HOST:PORT, bytes forwarded unchanged both ways and decoded live.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "packet_json.hpp"

namespace wmaze::proto {

struct SniffOptions {
  std::string device;  // what the client would have opened
  unsigned baud = 9600;
  std::string link;    // the path the client opens instead (a symlink to the new pty)
  int gap_ms = 100;    // a silence this long inside a frame reports it truncated (0: never)
  std::size_t max_events = 0;  // stop after this many decoded events (0: until a signal or the device closes)
  double duration_s = 0.0;     // stop after this long (0: no limit)
  bool summary = false;
};

// Runs until SIGINT/SIGTERM, the limits, or the device going away; each event goes to `out` as one JSON object
// ({"t": seconds since start, "dir": "host->device" | "device->host", then what wmaze-proto decode prints}), and a
// first {"sniff": {...}} line says where the client's pty is. Returns the exit code: 0, or 1 when the device was
// lost. Throws io::IoError (exit 2) when the device or the link path cannot be opened.
int run_sniff(const SniffOptions& options, const std::function<void(const Json&)>& out);

}  // namespace wmaze::proto
