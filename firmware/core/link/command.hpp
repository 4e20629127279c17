// link::Command: one client command (ID + typed arguments) as the cores see it, read through protocol::ArgReader.
#pragma once

#include <cstdint>
#include <span>

#include "wmaze/protocol/args.hpp"

namespace wmaze::firmware::link {

struct Command {
  std::uint8_t id = 0;
  std::span<const std::uint8_t> payload;  // bytes after the ID (valid only while the command is handled)

  // The first argument, when it is an int (an int type byte with missing bytes reads as 0, docs/arcos.md §7.3).
  bool has_int() const {
    const protocol::Arg arg = protocol::ArgReader(payload).next();
    return arg.usable() && arg.type == protocol::ArgType::kInt;
  }
  std::int32_t int_arg(std::int32_t fallback = 0) const {
    const protocol::Arg arg = protocol::ArgReader(payload).next();
    return arg.usable() && arg.type == protocol::ArgType::kInt ? arg.value : fallback;
  }
  // The first argument, when it is a string; empty otherwise.
  std::span<const std::uint8_t> string_arg() const {
    const protocol::Arg arg = protocol::ArgReader(payload).next();
    return arg.usable() && arg.type == protocol::ArgType::kString ? arg.text : std::span<const std::uint8_t>{};
  }
};

}  // namespace wmaze::firmware::link
