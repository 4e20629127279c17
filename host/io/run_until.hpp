// io::run_until: run an io_context's handlers until a condition holds or a wall-clock timeout passes.
#pragma once

#include <algorithm>
#include <chrono>

#include <asio/io_context.hpp>

#include "io/idle_hook.hpp"

namespace wmaze::io {

// Handlers of every device on `io` run meanwhile, so both serial links are read while one is waited for.
// Returns whether pred() held before the timeout. The context needs work (a pending read or a work guard).
// With an idle hook (idle_hook.hpp), everything ready is handled first, and the hook runs before each wait.
template <typename Pred>
bool run_until(asio::io_context& io, Pred&& pred, std::chrono::steady_clock::duration timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const IdleHook* hook = idle_hook(io);
  while (!pred()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    if (io.stopped()) io.restart();
    if (hook == nullptr) {
      io.run_one_for(deadline - now);
      continue;
    }
    if (io.poll() > 0) continue;  // something came in: look at pred() again before saying "waiting"
    (*hook)();
    io.run_one_for(std::min<std::chrono::steady_clock::duration>(deadline - now, hook->every()));
  }
  return true;
}

// Runs what is ready now without waiting.
inline void run_ready(asio::io_context& io) {
  if (io.stopped()) io.restart();
  io.poll();
}

}  // namespace wmaze::io
