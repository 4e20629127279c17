// robot::IrClient: IRPLATFORM is an edge that can be lost with its bytes; IRSTATUS repeats the level, so both count.
#include "robot/ir_client.hpp"

#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/packet_types.hpp"

namespace wmaze::robot {

namespace {
// How many IRSTATUS packets a CONFIG's reply is waited for before it is sent again (0.5 s at the board's 100 ms).
constexpr std::uint64_t kConfigWaitStatuses = 5;
}  // namespace

IrClient::IrClient(asio::io_context& io, IrOptions options) : options_(options), session_(io, "ir") {
  session_.set_on_frame([this](const protocol::FrameView& f) { on_frame(f); });
}

void IrClient::connect(const std::string& path) {
  path_ = path;
  session_.open(path, options_.session.baud);
  open_session();
}

bool IrClient::settings_took(const protocol::IrConfig& c) const {
  return (options_.threshold < 0 || c.threshold == options_.threshold) &&
         (options_.debounce_ms < 0 || c.debounce_ms == options_.debounce_ms) &&
         (options_.period_ms < 0 || c.period_ms == options_.period_ms);
}

void IrClient::open_session() {
  identity_ = session_.handshake(options_.session);
  have_sequence_ = false;
  // OPEN again while no IRSTATUS arrives (the stream shows the session is open; period 0 turns it off).
  const std::uint64_t first = state_.statuses;
  for (int attempt = 0; state_.statuses == first && options_.period_ms != 0; ++attempt) {
    if (session_.lost()) throw LinkError("ir " + path_ + ": link lost after the handshake");
    if (attempt >= options_.command_tries)
      throw LinkError("ir " + path_ + ": no IRSTATUS after OPEN (" + std::to_string(attempt) + " tries)");
    if (attempt > 0) ++session_.stats().open_retries;
    if (attempt > 1) session_.flush_device();
    session_.send_int(protocol::command::kOpen, 1);
    session_.run_until([&] { return state_.statuses > first || session_.lost(); }, options_.status_timeout / 4);
  }
  // The settings, then CONFIG: the IRCONFIG shows whether they took (set again when not).
  for (int attempt = 0;; ++attempt) {
    if (options_.threshold >= 0) set_threshold(options_.threshold);
    if (options_.debounce_ms >= 0) set_debounce_ms(options_.debounce_ms);
    if (options_.period_ms >= 0) set_period_ms(options_.period_ms);
    const std::optional<protocol::IrConfig> c = request_config();
    if (!c) {
      if (session_.lost()) throw LinkError("ir " + path_ + ": link lost waiting for IRCONFIG");
      throw LinkError("ir " + path_ + ": no IRCONFIG reply to CONFIG after " + std::to_string(options_.command_tries) +
                      " tries");
    }
    if (settings_took(*c)) break;
    if (attempt + 1 >= options_.command_tries)
      throw LinkError("ir " + path_ + ": the IRCONFIG shows other settings than IRTHRESH/IRDEBOUNCE/IRPERIOD sent (" +
                      std::to_string(attempt + 1) + " tries)");
    ++session_.stats().config_retries;
  }
}

void IrClient::disconnect() {
  if (session_.is_open() && !session_.lost()) session_.send_int(protocol::command::kClose, 1);
  session_.close();
}

bool IrClient::reconnect() {
  return session_.reconnect(path_, options_.session.baud, options_.reconnect_window, [this] { open_session(); });
}

bool IrClient::set_threshold(int raw) { return session_.send_int(protocol::command::kIrThresh, raw); }
bool IrClient::set_debounce_ms(int ms) { return session_.send_int(protocol::command::kIrDebounce, ms); }
bool IrClient::set_period_ms(int ms) { return session_.send_int(protocol::command::kIrPeriod, ms); }
bool IrClient::pulse() { return session_.send_command(protocol::command::kPulse); }

std::optional<protocol::IrConfig> IrClient::request_config() {
  const std::uint64_t before = configs_;
  for (int attempt = 0; attempt < options_.command_tries && configs_ == before && !session_.lost(); ++attempt) {
    if (attempt > 0) ++session_.stats().config_retries;
    if (attempt > 1) session_.flush_device();
    session_.send_int(protocol::command::kConfig, 1);
    // While the status stream runs the wait is counted in its packets (robot time); the wall clock is the bound.
    const std::uint64_t statuses = state_.statuses;
    session_.run_until([&] {
      return configs_ > before || (options_.period_ms != 0 && state_.statuses >= statuses + kConfigWaitStatuses) ||
             session_.lost();
    }, options_.reply_timeout);
  }
  if (configs_ == before) return std::nullopt;
  return config_;
}

void IrClient::arm() {
  latched_ = state_.detected;
  event_since_arm_ = false;
}

bool IrClient::wait_statuses(int count) {
  const std::uint64_t target = state_.statuses + static_cast<std::uint64_t>(count > 0 ? count : 0);
  return session_.run_until([&] { return state_.statuses >= target || session_.lost(); }, options_.status_timeout) &&
         !session_.lost();
}

void IrClient::on_frame(const protocol::FrameView& frame) {
  switch (frame.id()) {
    case protocol::packet::kIrStatus: {
      protocol::IrStatus s;
      if (protocol::decode_ir_status(frame, s) != protocol::DecodeStatus::kOk) return;
      const auto seq = static_cast<std::uint8_t>(s.sequence);
      if (have_sequence_) state_.sequence_gaps += static_cast<std::uint8_t>(seq - last_sequence_ - 1);
      have_sequence_ = true;
      last_sequence_ = seq;
      ++state_.statuses;
      state_.active_mask = static_cast<std::uint8_t>(s.active_mask);
      state_.detected = s.detected != 0;
      state_.raw = {static_cast<std::uint16_t>(s.raw0), static_cast<std::uint16_t>(s.raw1),
                    static_cast<std::uint16_t>(s.raw2), static_cast<std::uint16_t>(s.raw3)};
      state_.board_time_ms = static_cast<std::uint32_t>(s.time_ms);
      if (state_.detected && !latched_) {
        if (!event_since_arm_) ++state_.recovered;
        latched_ = true;
      }
      break;
    }
    case protocol::packet::kIrPlatform: {
      protocol::IrPlatform p;
      if (protocol::decode_ir_platform(frame, p) != protocol::DecodeStatus::kOk) return;
      ++state_.platform_events;
      event_since_arm_ = true;
      latched_ = true;
      break;
    }
    case protocol::packet::kIrConfig: {
      protocol::IrConfig c;
      if (protocol::decode_ir_config(frame, c) == protocol::DecodeStatus::kWrongId) return;
      config_ = c;
      ++configs_;
      break;
    }
    default: break;
  }
}

}  // namespace wmaze::robot
