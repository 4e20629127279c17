// io::IdleHook: work to do each time a thread is about to block in run_until on an io_context. wmaze-sim's
// lockstep clock needs it: the host reports there, at the one moment it has taken in all it was sent, that it is
// waiting (robot/sim_clock.hpp). An io_context without a hook blocks as before.
#pragma once

#include <chrono>
#include <functional>
#include <utility>

#include <asio/execution_context.hpp>
#include <asio/io_context.hpp>

namespace wmaze::io {

class IdleHook final : public asio::execution_context::service {
 public:
  using key_type = IdleHook;
  static inline asio::execution_context::id id;
  explicit IdleHook(asio::execution_context& context) : asio::execution_context::service(context) {}

  // While the thread stays blocked the hook runs again every `every` (a heartbeat: "still waiting").
  void set(std::function<void()> fn, std::chrono::milliseconds every) {
    fn_ = std::move(fn);
    every_ = every;
  }
  void operator()() const {
    if (fn_) fn_();
  }
  [[nodiscard]] bool active() const { return static_cast<bool>(fn_); }
  [[nodiscard]] std::chrono::milliseconds every() const { return every_; }

 private:
  void shutdown() override { fn_ = nullptr; }
  std::function<void()> fn_;
  std::chrono::milliseconds every_{50};
};

// Sets (or, with an empty fn, clears) the io_context's hook.
inline void set_idle_hook(asio::io_context& io, std::function<void()> fn,
                          std::chrono::milliseconds every = std::chrono::milliseconds(50)) {
  asio::use_service<IdleHook>(io).set(std::move(fn), every);
}

// The io_context's hook, or nullptr.
[[nodiscard]] inline const IdleHook* idle_hook(asio::io_context& io) {
  if (!asio::has_service<IdleHook>(io)) return nullptr;
  const IdleHook& h = asio::use_service<IdleHook>(io);
  return h.active() ? &h : nullptr;
}

}  // namespace wmaze::io
